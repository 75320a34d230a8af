/* Only for linking: the probe is measured, not run. 256 KiB of flash and
   16 KiB of RAM fit all three machines (the microbit's nRF51 is the least). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   : ORIGIN = 0x20000000, LENGTH = 16K
}
