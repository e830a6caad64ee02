#pragma once
// What this machine can hold, for checks that refuse work before it starts
// rather than letting an allocation fail halfway.
#include <string>

namespace schlieren {

// Physical memory in bytes; 0 when the system does not say.
double physicalMemoryBytes();

// Throws InvalidInput naming `what` and both amounts when `bytes` exceeds 80 %
// of physical memory.
void checkMemory(double bytes, const std::string& what);

// For a std::bad_alloc caught at an entry point: throws InvalidInput saying
// what was being allocated and about how much.
[[noreturn]] void throwOutOfMemory(const std::string& what, double bytes);

} // namespace schlieren
