# Toolchain file for bare-metal Arm Cortex-M builds with the GNU Arm Embedded toolchain
# (Debian: gcc-arm-none-eabi, binutils-arm-none-eabi). Used by firmware/target/ (check_target.sh):
#   cmake -S firmware/target -B build/target-m4 -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake -DDMC_CPU=cortex-m4
# The CPU flags (-mcpu, -mfloat-abi) are chosen by the project; this file fixes the tools and Thumb mode.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(DMC_ARM_PREFIX "arm-none-eabi-" CACHE STRING "Prefix of the bare-metal Arm GNU tools")
find_program(CMAKE_C_COMPILER NAMES ${DMC_ARM_PREFIX}gcc REQUIRED)
find_program(CMAKE_ASM_COMPILER NAMES ${DMC_ARM_PREFIX}gcc REQUIRED)
find_program(CMAKE_AR NAMES ${DMC_ARM_PREFIX}ar REQUIRED)
find_program(CMAKE_RANLIB NAMES ${DMC_ARM_PREFIX}ranlib REQUIRED)
find_program(CMAKE_OBJCOPY NAMES ${DMC_ARM_PREFIX}objcopy REQUIRED)
find_program(CMAKE_OBJDUMP NAMES ${DMC_ARM_PREFIX}objdump REQUIRED)
find_program(CMAKE_NM NAMES ${DMC_ARM_PREFIX}nm REQUIRED)
find_program(CMAKE_SIZE NAMES ${DMC_ARM_PREFIX}size REQUIRED)

set(CMAKE_C_FLAGS_INIT "-mthumb")
set(CMAKE_ASM_FLAGS_INIT "-mthumb")
# No startup files or C library at the compiler check: only compile and archive.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Never pick up host libraries or headers.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
