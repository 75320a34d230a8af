/*
 * Reset for the C firmware on mps2-an386: the vector table, then the
 * floating-point unit on, .data copied and .bss zeroed, newlib's
 * semihosting handles opened, main, and exit with its status (which QEMU
 * returns as its own through semihosting).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern int main(void);
extern void initialise_monitor_handles(void);

extern uint32_t __data_start__[], __data_end__[], __data_load__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __stack_top__[];

void reset_handler(void);
void fault_handler(void);

/* The Cortex-M vector table: the initial stack pointer, reset, and the
 * faults. Any fault ends the run with a failure. */
__attribute__((section(".vectors"), used)) static const uintptr_t vectors[16] = {
    (uintptr_t)__stack_top__,
    (uintptr_t)reset_handler,
    (uintptr_t)fault_handler, /* NMI */
    (uintptr_t)fault_handler, /* HardFault */
    (uintptr_t)fault_handler, /* MemManage */
    (uintptr_t)fault_handler, /* BusFault */
    (uintptr_t)fault_handler, /* UsageFault (the library's panic handler traps here) */
};

/* The Coprocessor Access Control Register: CP10 and CP11 (the FPU). */
#define CPACR (*(volatile uint32_t *)0xE000ED88u)

void reset_handler(void)
{
    /* Full access to the FPU before any floating-point instruction. */
    CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");

    memcpy(__data_start__, __data_load__,
           (size_t)((char *)__data_end__ - (char *)__data_start__));
    memset(__bss_start__, 0, (size_t)((char *)__bss_end__ - (char *)__bss_start__));

    initialise_monitor_handles();
    exit(main());
}

/* The hooks newlib's __libc_init_array and __libc_fini_array (which exit
 * calls) run; crti.o would supply them, but -nostartfiles leaves it out, and
 * this firmware has no constructors or destructors. */
void _init(void);
void _fini(void);
void _init(void) {}
void _fini(void) {}

void fault_handler(void)
{
    uint32_t ipsr;
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    printf("firmware: fault, exception %lu\n", (unsigned long)ipsr);
    exit(2);
}
