/* STM32G474RE in dual-bank mode (the factory default, DBANK=1): 2 x 256 KiB of flash in
 * 2 KiB pages, bank 1 at 0x0800_0000, bank 2 at 0x0804_0000. SRAM1+SRAM2 are 96 KiB at
 * 0x2000_0000 (CCM SRAM, 32 KiB at 0x1000_0000, is unused).
 *
 * FLASH: the code, bank 1 only (256 KiB): the CPU never fetches from bank 2, so erasing and
 *        writing the parameter pages there does not stall the control loop (read-while-write).
 * PARAMS: the parameter store, the last 8 pages of bank 2: 0x0807_C000..0x0808_0000
 *        (16 KiB). No section is placed there; the store reaches it through the flash driver.
 * RAM:   the image's budget, 32 KiB: statics and the stack together. The stack grows down from
 *        the end of this region; _stack_reserve below is what it is guaranteed (a budget, not
 *        a measurement: no G474 runs here).
 */
MEMORY
{
  FLASH  : ORIGIN = 0x08000000, LENGTH = 256K
  PARAMS : ORIGIN = 0x0807C000, LENGTH = 16K
  RAM    : ORIGIN = 0x20000000, LENGTH = 32K
}

/* The parameter pages, for the firmware (flash offsets from 0x0800_0000). */
__params_start = ORIGIN(PARAMS);
__params_end = ORIGIN(PARAMS) + LENGTH(PARAMS);

/* The stack the statics must leave free. */
_stack_reserve = 16K;
ASSERT(_stack_start - _stack_end >= _stack_reserve, "
The statics leave less than _stack_reserve (memory.x) of RAM for the stack.");
