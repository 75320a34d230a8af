/*
 * The C host test: links the host's librayhit_ffi.a, runs every check of
 * checks.c, and exits non-zero on any failure. Its last line is
 * "host: N passed, M failed". Built and run by `cargo xtask ffi`, with
 * AddressSanitizer and UBSan, against the library with every family and
 * against the library with spheres alone.
 */
#include <stdio.h>

#include "checks.h"
#include "pointer_vectors.h"

int main(void)
{
    rh_tally tally = {0, 0};
    printf("rayhit-ffi host test, families 0x%x\n", (unsigned)RH_TEST_FAMILIES);
    rh_check_statuses(&tally);
    printf("statuses: %lu checks\n", tally.passed + tally.failed);
    rh_check_vectors(&tally);
    rh_check_pointer_vectors(&tally);
    printf("host: %lu passed, %lu failed\n", tally.passed, tally.failed);
    return tally.failed == 0 ? 0 : 1;
}
