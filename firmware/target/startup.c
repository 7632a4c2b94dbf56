/* Minimal Cortex-M3/M4 start-up for the qemu mps2-an385 / mps2-an386 test runs (linker script mps2.ld).
 *
 * Vector table: initial SP, Reset_Handler and the system exceptions. Every fault ends the program through
 * semihosting with a non-zero status (and a message), so a crash in qemu is a failing exit code rather
 * than a hang. Reset_Handler copies .data, zeroes .bss, calls main and exits with main's return value.
 *
 * The program links with -nostdlib: memcpy / memset (which GCC may emit for struct copies and
 * initialisations even with -ffreestanding) are defined here. This file must be compiled with
 * -fno-tree-loop-distribute-patterns so that those loops are not turned back into calls to themselves. */
#include <stddef.h>
#include <stdint.h>

#include "semihost.h"

int main(void);

/* Linker-script symbols (mps2.ld). */
extern uint32_t __stack_top;
extern uint32_t __data_load_start, __data_start, __data_end;
extern uint32_t __bss_start, __bss_end;

_Noreturn void Reset_Handler(void);
void Default_Handler(void);

static _Noreturn void fault_exit(const char* what, int status) {
  semihost_write0("\n*** target fault: ");
  semihost_write0(what);
  semihost_write0("\n");
  semihost_exit(status);
}

static void NMI_Handler(void) { fault_exit("NMI", 0x72); }
static void HardFault_Handler(void) { fault_exit("HardFault", 0x73); }
static void MemManage_Handler(void) { fault_exit("MemManage", 0x74); }
static void BusFault_Handler(void) { fault_exit("BusFault", 0x75); }
static void UsageFault_Handler(void) { fault_exit("UsageFault", 0x76); }
void Default_Handler(void) { fault_exit("unexpected exception", 0x77); }

typedef union {
  void (*handler)(void);
  void* stack;
} vector_entry;

__attribute__((section(".isr_vector"), used)) static const vector_entry vector_table[16 + 32] = {
    [0] = {.stack = &__stack_top},
    [1] = {.handler = Reset_Handler},
    [2] = {.handler = NMI_Handler},
    [3] = {.handler = HardFault_Handler},
    [4] = {.handler = MemManage_Handler},
    [5] = {.handler = BusFault_Handler},
    [6] = {.handler = UsageFault_Handler},
    /* 7..10 reserved */
    [11] = {.handler = Default_Handler}, /* SVCall */
    [12] = {.handler = Default_Handler}, /* DebugMonitor */
    [14] = {.handler = Default_Handler}, /* PendSV */
    [15] = {.handler = Default_Handler}, /* SysTick */
    /* external interrupts 0..31: none is enabled; catch a stray one */
    [16] = {.handler = Default_Handler}, [17] = {.handler = Default_Handler}, [18] = {.handler = Default_Handler},
    [19] = {.handler = Default_Handler}, [20] = {.handler = Default_Handler}, [21] = {.handler = Default_Handler},
    [22] = {.handler = Default_Handler}, [23] = {.handler = Default_Handler}, [24] = {.handler = Default_Handler},
    [25] = {.handler = Default_Handler}, [26] = {.handler = Default_Handler}, [27] = {.handler = Default_Handler},
    [28] = {.handler = Default_Handler}, [29] = {.handler = Default_Handler}, [30] = {.handler = Default_Handler},
    [31] = {.handler = Default_Handler}, [32] = {.handler = Default_Handler}, [33] = {.handler = Default_Handler},
    [34] = {.handler = Default_Handler}, [35] = {.handler = Default_Handler}, [36] = {.handler = Default_Handler},
    [37] = {.handler = Default_Handler}, [38] = {.handler = Default_Handler}, [39] = {.handler = Default_Handler},
    [40] = {.handler = Default_Handler}, [41] = {.handler = Default_Handler}, [42] = {.handler = Default_Handler},
    [43] = {.handler = Default_Handler}, [44] = {.handler = Default_Handler}, [45] = {.handler = Default_Handler},
    [46] = {.handler = Default_Handler}, [47] = {.handler = Default_Handler},
};

_Noreturn void Reset_Handler(void) {
  /* Enable the MemManage, BusFault and UsageFault exceptions (SHCSR) so faults are reported by name,
   * and trap integer division by zero (CCR.DIV_0_TRP): the controller must never divide by zero. */
  volatile uint32_t* const shcsr = (volatile uint32_t*)0xE000ED24u;
  volatile uint32_t* const ccr = (volatile uint32_t*)0xE000ED14u;
  *shcsr |= (1u << 16) | (1u << 17) | (1u << 18);
  *ccr |= 1u << 4;

  const uint32_t* src = &__data_load_start;
  for (uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;

  semihost_exit(main());
}

void* memcpy(void* restrict dst, const void* restrict src, size_t n);
void* memset(void* dst, int c, size_t n);
void* memmove(void* dst, const void* src, size_t n);

void* memcpy(void* restrict dst, const void* restrict src, size_t n) {
  unsigned char* d = dst;
  const unsigned char* s = src;
  while (n--) *d++ = *s++;
  return dst;
}

void* memmove(void* dst, const void* src, size_t n) {
  unsigned char* d = dst;
  const unsigned char* s = src;
  if (d < s) {
    while (n--) *d++ = *s++;
  } else {
    while (n--) d[n] = s[n];
  }
  return dst;
}

void* memset(void* dst, int c, size_t n) {
  unsigned char* d = dst;
  while (n--) *d++ = (unsigned char)c;
  return dst;
}
