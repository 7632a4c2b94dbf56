# Host side of the Cortex-M checks. include()d from firmware/CMakeLists.txt after the dmc_fw library target.
#
#   dmc_fw_vector_runner        host build of vector_runner.c (reference output for the qemu runs)
#   dmc_fw_gen_vector_config    writes vector_config.h (the four joint configurations)
#   dmc_qemu_insn_plugin        qemu TCG plugin counting instructions in an address range
#   tests  firmware.vector_config_up_to_date              (label firmware)
#          target.cortex_m3, target.cortex_m4             (label target; need arm-none-eabi-gcc and qemu)
#   target fw_insn_count        runs the m4 check and prints insn_per_joint_tick
set(dmc_fw_target_dir ${CMAKE_CURRENT_LIST_DIR})

add_executable(dmc_fw_vector_runner ${dmc_fw_target_dir}/vector_runner.c)
target_include_directories(dmc_fw_vector_runner PRIVATE ${dmc_fw_target_dir})
target_link_libraries(dmc_fw_vector_runner PRIVATE dmc_fw)
set_target_properties(dmc_fw_vector_runner PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(dmc_fw_vector_runner PRIVATE -Wall -Wextra -Wpedantic -Werror)

add_executable(dmc_fw_gen_vector_config ${dmc_fw_target_dir}/gen_vector_config.c)
target_link_libraries(dmc_fw_gen_vector_config PRIVATE dmc_fw)
set_target_properties(dmc_fw_gen_vector_config PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(dmc_fw_gen_vector_config PRIVATE -Wall -Wextra -Wpedantic -Werror)

add_test(NAME firmware.vector_config_up_to_date
         COMMAND bash -c "\"$1\" \"$2\" || exit 1; diff -u \"$3\" \"$2\" || { echo \"vector_config.h is out of date: regenerate with: $1 $3\"; exit 1; }"
                 check $<TARGET_FILE:dmc_fw_gen_vector_config> ${CMAKE_CURRENT_BINARY_DIR}/vector_config.h
                 ${dmc_fw_target_dir}/vector_config.h)
set_tests_properties(firmware.vector_config_up_to_date PROPERTIES LABELS "firmware")

# The plugin is loaded by qemu (dlopen): a plain shared object, never instrumented by sanitizers (an ASan
# plugin cannot be loaded into an uninstrumented qemu), exporting only the plugin entry points.
add_library(dmc_qemu_insn_plugin MODULE ${dmc_fw_target_dir}/qemu_insn_plugin.c)
set_target_properties(dmc_qemu_insn_plugin PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
target_compile_options(dmc_qemu_insn_plugin PRIVATE -Wall -Wextra -Wpedantic -Werror -fno-sanitize=all)
target_link_options(dmc_qemu_insn_plugin PRIVATE -fno-sanitize=all)

find_program(DMC_ARM_GCC arm-none-eabi-gcc)
find_program(DMC_QEMU_ARM qemu-system-arm)
if(DMC_ARM_GCC AND DMC_QEMU_ARM)
  foreach(cpu m3 m4)
    add_test(NAME target.cortex_${cpu}
             COMMAND bash ${dmc_fw_target_dir}/check_target.sh ${cpu} $<TARGET_FILE:dmc_fw_vector_runner>
                     $<TARGET_FILE:dmc_qemu_insn_plugin> ${CMAKE_CURRENT_BINARY_DIR}/target_${cpu})
    set_tests_properties(target.cortex_${cpu} PROPERTIES LABELS "target" TIMEOUT 900
                         ENVIRONMENT "DMC_CMAKE=${CMAKE_COMMAND}")
  endforeach()
  add_custom_target(fw_insn_count
    COMMAND ${CMAKE_COMMAND} -E env DMC_CMAKE=${CMAKE_COMMAND}
            bash ${dmc_fw_target_dir}/check_target.sh m4 $<TARGET_FILE:dmc_fw_vector_runner>
            $<TARGET_FILE:dmc_qemu_insn_plugin> ${CMAKE_CURRENT_BINARY_DIR}/target_insn_count
    DEPENDS dmc_fw_vector_runner dmc_qemu_insn_plugin
    COMMENT "Cortex-M4 instruction count of the joint-controller tick (qemu mps2-an386)"
    USES_TERMINAL VERBATIM)
else()
  message(STATUS "arm-none-eabi-gcc or qemu-system-arm not found: the target.cortex_m3/m4 tests and "
                 "fw_insn_count are not available")
  add_custom_target(fw_insn_count
    COMMAND ${CMAKE_COMMAND} -E echo "fw_insn_count needs arm-none-eabi-gcc and qemu-system-arm"
    COMMAND ${CMAKE_COMMAND} -E false VERBATIM)
endif()
