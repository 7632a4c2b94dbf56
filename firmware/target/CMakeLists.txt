# Cortex-M build of the joint controller and of the qemu vector runner. A standalone project, configured
# with the bare-metal toolchain (normally by check_target.sh):
#   cmake -S firmware/target -B <dir> -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake -DDMC_CPU=cortex-m4
#   cmake --build <dir>
# Products: the controller objects (joint_controller, protocol; sizes printed after the build) and
# vector_runner.elf for qemu mps2-an385 (Cortex-M3) / mps2-an386 (Cortex-M4), linked with mps2.ld.
cmake_minimum_required(VERSION 3.20)
project(dmc_fw_target LANGUAGES C)

if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic" OR NOT CMAKE_C_COMPILER_ID STREQUAL "GNU")
  message(FATAL_ERROR "firmware/target is a bare-metal project: configure it with "
                      "-DCMAKE_TOOLCHAIN_FILE=<repo>/cmake/arm-none-eabi.cmake")
endif()

set(DMC_CPU "cortex-m4" CACHE STRING "Target core: cortex-m3 or cortex-m4")
set_property(CACHE DMC_CPU PROPERTY STRINGS cortex-m3 cortex-m4)
if(DMC_CPU STREQUAL "cortex-m3")
  set(dmc_cpu_flags -mcpu=cortex-m3 -mthumb)
elseif(DMC_CPU STREQUAL "cortex-m4")
  # The tick is integer-only: the soft-float ABI is fine and keeps the M3 and M4 objects interchangeable.
  set(dmc_cpu_flags -mcpu=cortex-m4 -mthumb -mfloat-abi=soft)
else()
  message(FATAL_ERROR "DMC_CPU must be cortex-m3 or cortex-m4, not '${DMC_CPU}'")
endif()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# The optimisation level is fixed below (-O2), whatever the build type.
set(CMAKE_C_FLAGS_RELEASE "")
set(CMAKE_C_FLAGS_DEBUG "-g")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-g")
set(CMAKE_C_FLAGS_MINSIZEREL "")
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

set(fw_dir ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(dmc_fw_cflags ${dmc_cpu_flags} -std=c11 -O2 -g -Wall -Wextra -Wpedantic -Werror -ffreestanding -fno-common)

# The controller: exactly the flags a board build would use. An OBJECT library, so that the objects
# keep their names (the linker script places them by name) and can be checked one by one.
add_library(dmc_fw_controller OBJECT ${fw_dir}/src/joint_controller.c ${fw_dir}/src/protocol.c)
target_include_directories(dmc_fw_controller PRIVATE ${fw_dir}/include)
target_compile_options(dmc_fw_controller PRIVATE ${dmc_fw_cflags} -fstack-usage)

# The qemu test program (semihosting, no C library).
add_executable(vector_runner.elf vector_runner.c startup.c semihost.c $<TARGET_OBJECTS:dmc_fw_controller>)
target_include_directories(vector_runner.elf PRIVATE ${fw_dir}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(vector_runner.elf PRIVATE DMC_FW_TARGET=1)
target_compile_options(vector_runner.elf PRIVATE ${dmc_fw_cflags})
# startup.c defines memcpy/memset: keep GCC from turning their loops back into calls to themselves.
set_source_files_properties(startup.c PROPERTIES COMPILE_OPTIONS "-fno-tree-loop-distribute-patterns;-fno-builtin")
target_link_options(vector_runner.elf PRIVATE ${dmc_cpu_flags} -nostdlib -nostartfiles
                    -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/vector_runner.map)
set_target_properties(vector_runner.elf PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)

# Steady-state programs for the instruction counter: one joint held in one mode (steady_runner.c), with
# the command flags of that mode (current_torque_fc: gear-friction compensation on, flag bit 1).
set(dmc_steady_runs current_torque_fc:CURRENT_TORQUE:DMC_FW_FLAG_FRICTION_COMP current_torque:CURRENT_TORQUE:0
                    position:POSITION:0 damp:DAMP:0 off:OFF:0)
foreach(run ${dmc_steady_runs})
  string(REPLACE ":" ";" run ${run})
  list(GET run 0 m)
  list(GET run 1 mode)
  list(GET run 2 flags)
  add_executable(steady_${m}.elf steady_runner.c startup.c semihost.c $<TARGET_OBJECTS:dmc_fw_controller>)
  target_include_directories(steady_${m}.elf PRIVATE ${fw_dir}/include ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(steady_${m}.elf PRIVATE DMC_FW_TARGET=1 DMC_STEADY_MODE=DMC_FW_MODE_${mode}
                             DMC_STEADY_FLAGS=${flags})
  target_compile_options(steady_${m}.elf PRIVATE ${dmc_fw_cflags})
  target_link_options(steady_${m}.elf PRIVATE ${dmc_cpu_flags} -nostdlib -nostartfiles
                      -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
  set_target_properties(steady_${m}.elf PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
endforeach()

# Where the objects are, for check_target.sh (nm -u, size) and for people.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/controller_objects.txt
     CONTENT "$<JOIN:$<TARGET_OBJECTS:dmc_fw_controller>,\n>\n")

add_custom_command(TARGET vector_runner.elf POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E echo "dmc_fw controller objects (${DMC_CPU}):"
  COMMAND ${CMAKE_SIZE} $<TARGET_OBJECTS:dmc_fw_controller>
  COMMAND ${CMAKE_SIZE} $<TARGET_FILE:vector_runner.elf>
  COMMAND_EXPAND_LISTS VERBATIM)
