# Curated warning set and sanitizer flags for smcsynth's own targets.
# Third-party headers are included as SYSTEM so that their warnings do not count.
# -Wnull-dereference is left out: it fires on Eigen code inlined into ours (flow-based,
# so SYSTEM headers do not silence it).
if(NOT TARGET smcsynth_build_flags)
  add_library(smcsynth_build_flags INTERFACE)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(smcsynth_build_flags INTERFACE
      -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
      -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wcast-align
      -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
      -Wmissing-declarations)
    if(SMCSYNTH_WERROR)
      target_compile_options(smcsynth_build_flags INTERFACE -Werror)
    endif()
    if(SMCSYNTH_SANITIZE)
      string(REPLACE ";" "," _smc_san "${SMCSYNTH_SANITIZE}")
      target_compile_options(smcsynth_build_flags INTERFACE
        -fsanitize=${_smc_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
      target_link_options(smcsynth_build_flags INTERFACE -fsanitize=${_smc_san})
    endif()
  elseif(MSVC)
    target_compile_options(smcsynth_build_flags INTERFACE /W4 $<$<BOOL:${SMCSYNTH_WERROR}>:/WX>)
  endif()
endif()

# smcsynth_strict(target): attach the warning set privately (never exported).
function(smcsynth_strict target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:smcsynth_build_flags>)
endfunction()
