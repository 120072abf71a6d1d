// Cortex-M4 startup: vector table, .data copy, .bss clear, FPU enable, static constructors.
#include <cstdint>

extern "C" {
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
void firmware_main();
void Reset_Handler();
void Default_Handler();
}

extern "C" void Default_Handler() {
  for (;;) {
  }
}

extern "C" void Reset_Handler() {
  for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* p = &_sbss; p < &_ebss;) *p++ = 0;
  // CPACR: full access to CP10/CP11 (the FPU) before any float instruction runs.
  *reinterpret_cast<volatile uint32_t*>(0xE000ED88u) |= 0xFu << 20;
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  firmware_main();
  for (;;) {
  }
}

// Core exceptions only; the node polls its peripherals (no interrupt handlers needed).
__attribute__((section(".isr_vector"), used)) static void (*const g_vectors[16])() = {
    reinterpret_cast<void (*)()>(&_estack), Reset_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, nullptr, nullptr, nullptr, nullptr, Default_Handler, Default_Handler,
    nullptr, Default_Handler, Default_Handler};
