cmake_minimum_required(VERSION 3.25)
project(fovea VERSION 0.1.0 DESCRIPTION "Focus+context process monitor" LANGUAGES C CXX)

option(FOVEA_BUILD_TESTS "Build the test executables" ON)
option(FOVEA_BUILD_BENCH "Build the benchmarks (make bench)" ON)
option(FOVEA_BUILD_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)
# make bench sets this: every benchmark peer (OpenCV, VTK) must be found, or the configure
# fails saying which package to install, so no comparison is left out without a word.
option(FOVEA_BENCH_PEERS "Fail when a benchmark's peer library is not found" OFF)
set(FOVEA_SANITIZE "" CACHE STRING "Sanitizers for our own code: address,undefined or thread")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(glm REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Boost 1.74 REQUIRED)

# Every target of ours goes through this: warnings are errors, sanitizers apply,
# and includes are rooted at the repository ("models/ring.h").
function(fovea_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -Wshadow -Wnon-virtual-dtor
    -Wno-missing-field-initializers  # designated initializers rely on member defaults
    -Wno-restrict)  # g++ 12 false positive on std::string operator+ at -O3 (GCC bug 105329)
  get_target_property(kind ${target} TYPE)
  if(FOVEA_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${FOVEA_SANITIZE} -fno-omit-frame-pointer)
    if(FOVEA_SANITIZE MATCHES "undefined")
      # Undefined behaviour stops the test that meets it, as ASan's errors do, instead
      # of a message that a passing run hides.
      target_compile_options(${target} PRIVATE -fno-sanitize-recover=undefined)
    endif()
    if(kind STREQUAL "EXECUTABLE")
      target_link_options(${target} PRIVATE -fsanitize=${FOVEA_SANITIZE})
    else()
      target_link_options(${target} INTERFACE -fsanitize=${FOVEA_SANITIZE})
    endif()
  endif()
endfunction()

add_subdirectory(models)
add_subdirectory(adapters)
add_subdirectory(layouts)
add_subdirectory(instruments)
add_subdirectory(runtime)

if(FOVEA_BUILD_TESTS OR FOVEA_BUILD_BENCH)
  enable_testing()
  add_subdirectory(tests)
endif()

install(TARGETS fovea RUNTIME DESTINATION bin)
