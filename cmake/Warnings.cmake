# Project-wide warning and sanitizer flags, applied through an interface target so that
# third-party headers (included as SYSTEM) do not trip -Werror.
add_library(waverley_flags INTERFACE)
target_compile_options(waverley_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                -Wnon-virtual-dtor -Wold-style-cast
                                                )
if(WAVERLEY_WERROR)
  target_compile_options(waverley_flags INTERFACE -Werror)
endif()
if(WAVERLEY_SANITIZE)
  target_compile_options(waverley_flags INTERFACE -fsanitize=address,undefined
                                                  -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(waverley_flags INTERFACE -fsanitize=address,undefined)
endif()
