#include "semihost.h"

#define SYS_WRITE0 0x04u
#define SYS_EXIT 0x18u
#define SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_RUN_TIME_ERROR_UNKNOWN 0x20023u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uint32_t semihost_call(uint32_t op, const volatile void* arg) {
  register uint32_t r0 __asm__("r0") = op;
  register const volatile void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void semihost_write0(const char* s) { (void)semihost_call(SYS_WRITE0, s); }

_Noreturn void semihost_exit(int status) {
  if (status == 0) {
    /* A32/T32 SYS_EXIT: r1 holds the reason itself, not a parameter block. */
    (void)semihost_call(SYS_EXIT, (const volatile void*)(uintptr_t)ADP_STOPPED_APPLICATION_EXIT);
  } else {
    volatile uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    /* Only reached when the host does not implement SYS_EXIT_EXTENDED. */
    (void)semihost_call(SYS_EXIT, (const volatile void*)(uintptr_t)ADP_STOPPED_RUN_TIME_ERROR_UNKNOWN);
  }
  for (;;) {
    __asm__ volatile("bkpt 0x00");
  }
}
