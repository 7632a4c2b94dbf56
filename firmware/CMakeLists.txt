# Joint-controller firmware: C11, freestanding, depends on nothing else in this repository.
# The host library (tests, co-simulation, the whole-body layer's frame codec) is built here; the Cortex-M
# builds are a separate CMake project (target/) configured with cmake/arm-none-eabi.cmake by the tests.
add_library(dmc_fw STATIC src/joint_controller.c src/protocol.c host/config_host.c)
target_include_directories(dmc_fw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(dmc_fw PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
target_compile_options(dmc_fw PRIVATE $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Werror -Wconversion -Wshadow>)
target_link_libraries(dmc_fw PUBLIC m)

if(DMC_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(dmc_fw_tests tests/test_fixed.cpp tests/test_config.cpp tests/test_protocol.cpp tests/test_frame_si.cpp
                              tests/test_controller.cpp tests/test_closed_loop.cpp)
  target_link_libraries(dmc_fw_tests PRIVATE dmc_fw GTest::gtest_main dmc_warnings)
  gtest_discover_tests(dmc_fw_tests PROPERTIES LABELS "firmware" DISCOVERY_TIMEOUT 60)

  # Frame-decoder fuzzing with libFuzzer (clang), bounded in time.
  find_program(DMC_CLANG NAMES clang clang-14)
  if(DMC_CLANG)
    add_test(NAME firmware.fuzz_frame_decoder
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_fuzz.sh ${DMC_CLANG} ${CMAKE_CURRENT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/fuzz 20)
    set_tests_properties(firmware.fuzz_frame_decoder PROPERTIES LABELS "firmware;fuzz" TIMEOUT 300)
  else()
    message(WARNING "clang not found: the frame-decoder fuzz test is not registered")
  endif()
  include(${CMAKE_CURRENT_SOURCE_DIR}/target/host_side.cmake OPTIONAL)
endif()
