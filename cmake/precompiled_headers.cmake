# Precompiled headers: the standard library and Eigen headers that nearly every file of a large
# target includes, parsed once per target instead of once per file (the build is most of CI's
# time on two cores; docs/SPEED.md, "Build time"). Turn off to check that every file includes
# what it uses, or for a compiler cache that cannot cache precompiled headers (ccache can, with
# CCACHE_SLOPPINESS=pch_defines,time_macros).
option(AFFORDANCE_PRECOMPILED_HEADERS "Precompile the common headers of the large targets" ON)

set(AFFORDANCE_COMMON_HEADERS
    <algorithm> <array> <chrono> <cmath> <cstdint> <cstring> <filesystem> <functional> <map>
    <memory> <mutex> <optional> <random> <set> <sstream> <string> <string_view> <thread>
    <unordered_map> <utility> <vector> <Eigen/Core>)

# affordance_precompile(target [HEADER...]): the common headers, and any given, precompiled for
# `target`'s own files.
function(affordance_precompile target)
  if(AFFORDANCE_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE ${AFFORDANCE_COMMON_HEADERS} ${ARGN})
    target_compile_options(${target} PRIVATE -Winvalid-pch)
  endif()
endfunction()

# affordance_precompile_like(target donor): `target` reuses `donor`'s precompiled header (the
# same compile flags needed: GCC ignores a header built with others, warned by -Winvalid-pch).
function(affordance_precompile_like target donor)
  if(AFFORDANCE_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} REUSE_FROM ${donor})
    target_compile_options(${target} PRIVATE -Winvalid-pch)
  endif()
endfunction()
