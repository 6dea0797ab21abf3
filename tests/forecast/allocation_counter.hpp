// Every heap allocation in the forecast test program is counted: allocation_counter.cpp puts
// malloc, calloc and realloc in front of glibc's (which operator new and Eigen both call), so
// that a test can assert that a stretch of code made none.
#pragma once

namespace waverley::forecast::test {

// False under AddressSanitizer, which owns malloc itself: nothing is counted there.
bool counting_allocations();
long allocation_count();

}  // namespace waverley::forecast::test
