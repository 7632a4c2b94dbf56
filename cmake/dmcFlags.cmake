# Warnings for the project's own targets (never exported: consumers choose their own flags).
add_library(dmc_warnings INTERFACE)
target_compile_options(dmc_warnings INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Werror>
  $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-Wall -Wextra -Wpedantic -Werror>)

# Debian's Simbody 3.7 was built without NDEBUG; its headers change object layout with NDEBUG, and a
# consumer built with -DNDEBUG crashes in realizeTopology(). Everything that includes Simbody links this.
add_library(dmc_simbody_abi INTERFACE)
# GCC 12 also reports -Warray-bounds false positives inside SimTK's strided Vec/Row templates once they are
# inlined (seen with the sanitizer flags); ASan checks real out-of-bounds accesses at run time instead.
target_compile_options(dmc_simbody_abi INTERFACE -UNDEBUG $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
# -UNDEBUG also turns Eigen's assertions on, since Eigen keys them on NDEBUG. Every other Release target has them
# off, and here they were 8 % of the co-simulation step's instructions (callgrind, torque-controlled sitting): in
# Release they stay off here too. The sanitize and debug presets keep them.
target_compile_definitions(dmc_simbody_abi INTERFACE $<$<CONFIG:Release>:EIGEN_NO_DEBUG>)
