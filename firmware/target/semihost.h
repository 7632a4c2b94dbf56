/* Freestanding Arm semihosting (AArch32 / Thumb, "BKPT 0xAB") for the qemu test runs.
 * No libc: only the two calls the target programs need. */
#ifndef DMC_FW_TARGET_SEMIHOST_H
#define DMC_FW_TARGET_SEMIHOST_H

#include <stdint.h>

/* SYS_WRITE0: write a NUL-terminated string to the debug console (qemu: its stdout). */
void semihost_write0(const char* s);

/* Exit the program with `status`. 0 uses SYS_EXIT with ADP_Stopped_ApplicationExit (exit code 0 on every
 * host). A non-zero status uses SYS_EXIT_EXTENDED (semihosting v2; QEMU >= 5.0 honours it on A32/T32 and
 * M profile, so qemu's exit code is the status); a host without it gets ADP_Stopped_RunTimeErrorUnknown,
 * which QEMU reports as exit code 1. Never returns. */
_Noreturn void semihost_exit(int status);

#endif /* DMC_FW_TARGET_SEMIHOST_H */
