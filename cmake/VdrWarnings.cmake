# Warnings are set once, here, for every target of the project: -Wall -Wextra
# -Wpedantic as errors. Third-party headers come in as SYSTEM (imported targets
# are SYSTEM by default; generated code gets its own, relaxed, options).
add_compile_options(-Wall -Wextra -Wpedantic -Werror)

if(VDR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(VDR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VDR_FUZZ needs clang++ (libFuzzer): cmake --preset fuzz")
  endif()
  # Libraries get the coverage instrumentation; the harnesses add -fsanitize=fuzzer (the
  # libFuzzer main) at link time. A UBSan finding aborts, so that libFuzzer keeps its input.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Generated code (fastddsgen) is not ours to fix: compile it without -Werror.
function(vdr_relax_warnings target)
  target_compile_options(${target} PRIVATE -Wno-error -Wno-unused-parameter -Wno-unused-variable
                                           -Wno-pedantic)
endfunction()
