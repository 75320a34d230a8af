/*
 * The C firmware: links the thumbv7em-none-eabihf librayhit_ffi.a into a
 * newlib program for mps2-an386 (Cortex-M4F, hardware single-precision
 * floats), runs every check of checks.c (bad inputs, exact answers, and the
 * vectors: rayhit's own answers computed on the host, compared bit for
 * bit), prints the tally over semihosting and exits with status 0 only if
 * every check passed. Its last line is "firmware: N passed, M failed".
 *
 * Run by `cargo xtask ffi` under
 *   qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic
 *     -semihosting-config enable=on,target=native -kernel firmware.elf
 */
#include <stdio.h>

#include "checks.h"
#include "pointer_vectors.h"

int main(void)
{
    rh_tally tally = {0, 0};
    printf("rayhit-ffi C firmware on Cortex-M4F (mps2-an386), families 0x%x\n",
           (unsigned)RH_TEST_FAMILIES);
    rh_check_statuses(&tally);
    printf("statuses: %lu checks\n", tally.passed + tally.failed);
    rh_check_vectors(&tally);
    rh_check_pointer_vectors(&tally);
    printf("firmware: %lu passed, %lu failed\n", tally.passed, tally.failed);
    return tally.failed == 0 ? 0 : 1;
}
