# Warning and sanitizer flags applied to every project target through netrec_options.
add_library(netrec_options INTERFACE)
target_compile_options(netrec_options INTERFACE -Wall -Wextra -Wpedantic
  # lcm-gen emits message constants as unnamed enums; OR-ing two status flags is intended.
  $<$<COMPILE_LANGUAGE:CXX>:-Wno-deprecated-enum-enum-conversion>)
if(NETREC_WERROR)
  target_compile_options(netrec_options INTERFACE -Werror)
endif()
if(NETREC_SANITIZE)
  target_compile_options(netrec_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(netrec_options INTERFACE -fsanitize=address,undefined)
endif()
if(NETREC_FUZZ)
  # Coverage instrumentation on every project library, so libFuzzer sees into the parsers.
  target_compile_options(netrec_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(netrec_options INTERFACE -fsanitize=address,undefined)
endif()
