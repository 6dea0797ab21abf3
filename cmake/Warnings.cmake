# Project-wide warning and sanitizer flags, applied through an interface target so that
# third-party headers (included as SYSTEM) do not trip -Werror.
add_library(waverley_flags INTERFACE)
# The version every program prints with --version (waverley/protocol/command_line.hpp).
target_compile_definitions(waverley_flags INTERFACE WAVERLEY_VERSION="${PROJECT_VERSION}")
target_compile_options(waverley_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                -Wnon-virtual-dtor -Wold-style-cast)
# GCC 12 reports false -Wrestrict on std::string concatenation at -O2+ (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(waverley_flags INTERFACE -Wno-restrict)
endif()
if(WAVERLEY_WERROR)
  target_compile_options(waverley_flags INTERFACE -Werror)
endif()
if(WAVERLEY_SANITIZE)
  # UBSan without its null and alignment checks: AddressSanitizer already stops on every null
  # dereference, x86-64 does not fault on misaligned access, and those two checks instrument
  # every pointer use, which made the sanitizer build about 30 % slower to compile.
  target_compile_options(waverley_flags INTERFACE -fsanitize=address,undefined
                                                  -fno-sanitize=null,alignment
                                                  -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(waverley_flags INTERFACE -fsanitize=address,undefined)
endif()

# With the sanitizers' instrumentation GCC 12 reports false -Wmaybe-uninitialized inside
# libstdc++'s std::function as std::regex uses it (the GCC manual warns that sanitizers make this
# warning unreliable). For the targets that use std::regex, in sanitizer builds only; the Release
# build keeps the warning everywhere.
function(waverley_regex_sanitizer_workaround target)
  if(WAVERLEY_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()
