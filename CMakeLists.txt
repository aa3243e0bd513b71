cmake_minimum_required(VERSION 3.22)
project(proclod VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and benchmarks by default only when proclod is the top-level project
# (not when a consumer adds it with add_subdirectory or FetchContent).
option(PROCLOD_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(PROCLOD_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(PROCLOD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PROCLOD_WERROR "Treat compiler warnings as errors" OFF)
include(GNUInstallDirs)

if(PROCLOD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)
# Offscreen rendering: EGL (surfaceless Mesa, llvmpipe without a GPU) with
# OpenGL loaded through libepoxy; PNG through libspng.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)

set(PROCLOD_WARNINGS -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict positives inside std::string concatenation
  # at -O2 (GCC bug 105329); nothing in our code is affected.
  list(APPEND PROCLOD_WARNINGS -Wno-restrict)
endif()
if(PROCLOD_WERROR)
  list(APPEND PROCLOD_WARNINGS -Werror)
endif()

# proclod/version.hpp, generated.
set(PROCLOD_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(cmake/version.hpp.in ${PROCLOD_GENERATED_INCLUDE}/proclod/version.hpp @ONLY)

# ---- the library: one object library per room of the pipeline -----------------
# Each room (src/NAME) sees only the rooms it may use: its include path is a
# folder of links to those rooms' source folders and to the public headers they
# own, so an include that goes up the pipeline fails the build. Rooms also link
# only the third-party libraries they use. docs/ARCHITECTURE.md describes them.
set(PROCLOD_ROOMS "")
set(PROCLOD_ROOM_INCLUDES ${CMAKE_CURRENT_BINARY_DIR}/rooms)
# Public headers (include/proclod/) by the room that owns them.
set(PROCLOD_PUBLIC_core diagnostics.hpp limits.hpp)  # and the generated version.hpp
set(PROCLOD_PUBLIC_geometry geometry.hpp model.hpp camera.hpp lot.hpp)
set(PROCLOD_PUBLIC_resolve rules.hpp)
set(PROCLOD_PUBLIC_interp derive.hpp)
set(PROCLOD_PUBLIC_lod lod.hpp)
set(PROCLOD_PUBLIC_io io.hpp lot_map.hpp)
set(PROCLOD_PUBLIC_render render.hpp image.hpp image_metrics.hpp)

# proclod_room(NAME [DEPS room...] [LIBS target...]): DEPS are the rooms NAME
# includes directly; the rooms below them come along.
function(proclod_room name)
  cmake_parse_arguments(R "" "" "DEPS;LIBS" ${ARGN})
  set(allowed ${name})
  foreach(dep ${R_DEPS})
    get_property(below GLOBAL PROPERTY PROCLOD_ROOM_SEES_${dep})
    if(NOT below)
      message(FATAL_ERROR "room ${name} depends on ${dep}, which is not defined before it")
    endif()
    list(APPEND allowed ${below})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  set_property(GLOBAL PROPERTY PROCLOD_ROOM_SEES_${name} ${allowed})
  set(inc ${PROCLOD_ROOM_INCLUDES}/${name})
  file(REMOVE_RECURSE ${inc})
  file(MAKE_DIRECTORY ${inc}/proclod)
  foreach(room ${allowed})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/src/${room} ${inc}/${room} SYMBOLIC)
    foreach(header ${PROCLOD_PUBLIC_${room}})
      file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/include/proclod/${header} ${inc}/proclod/${header} SYMBOLIC)
    endforeach()
  endforeach()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(proclod_${name} OBJECT ${sources})
  target_include_directories(proclod_${name} PRIVATE ${inc} ${PROCLOD_GENERATED_INCLUDE})
  target_compile_options(proclod_${name} PRIVATE ${PROCLOD_WARNINGS})
  target_compile_definitions(proclod_${name} PRIVATE GLM_ENABLE_EXPERIMENTAL)
  target_link_libraries(proclod_${name} PRIVATE glm::glm ${R_LIBS})
  set(PROCLOD_ROOMS ${PROCLOD_ROOMS} ${name} PARENT_SCOPE)
endfunction()

proclod_room(core LIBS fmt::fmt)
proclod_room(geometry DEPS core LIBS PkgConfig::POLYCLIPPING)
proclod_room(grammar DEPS geometry LIBS fmt::fmt tomlplusplus::tomlplusplus)
proclod_room(resolve DEPS grammar LIBS fmt::fmt)
proclod_room(graph DEPS resolve LIBS fmt::fmt)
proclod_room(rewrite DEPS graph LIBS fmt::fmt)
proclod_room(assets DEPS geometry LIBS tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json stb)
proclod_room(interp DEPS resolve assets LIBS fmt::fmt TBB::tbb)
proclod_room(simplify DEPS geometry LIBS meshoptimizer::meshoptimizer)
proclod_room(lod DEPS rewrite interp simplify LIBS fmt::fmt TBB::tbb)
proclod_room(io DEPS assets LIBS nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader tomlplusplus::tomlplusplus)
proclod_room(render DEPS lod io LIBS TBB::tbb PkgConfig::EPOXY PkgConfig::EGL PkgConfig::SPNG)

set(PROCLOD_OBJECTS "")
foreach(room ${PROCLOD_ROOMS})
  list(APPEND PROCLOD_OBJECTS $<TARGET_OBJECTS:proclod_${room}>)
endforeach()
add_library(proclod STATIC ${PROCLOD_OBJECTS})
add_library(proclod::proclod ALIAS proclod)
target_include_directories(proclod PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<BUILD_INTERFACE:${PROCLOD_GENERATED_INCLUDE}>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(proclod PUBLIC cxx_std_20)
target_compile_definitions(proclod PUBLIC GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(proclod PUBLIC glm::glm fmt::fmt
                              PRIVATE nlohmann_json::nlohmann_json TBB::tbb tinyobjloader::tinyobjloader
                                      meshoptimizer::meshoptimizer tomlplusplus::tomlplusplus TinyGLTF::TinyGLTF
                                      PkgConfig::POLYCLIPPING PkgConfig::EPOXY PkgConfig::EGL PkgConfig::SPNG stb)
# The project's own programs (CLI, tests, fuzzers, benchmarks) also use the
# internal headers of every room.
add_library(proclod_internal INTERFACE)
target_include_directories(proclod_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(proclod_internal INTERFACE proclod)
# Every executable of a sanitizer or fuzzing build gets the project's default
# sanitizer options (see the file).
if(PROCLOD_SANITIZE OR PROCLOD_FUZZ)
  target_sources(proclod INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cmake/sanitizer_defaults.cpp>)
endif()

# ---- install: headers, the library, a CMake package and a pkg-config file -------
include(CMakePackageConfigHelpers)
install(TARGETS proclod EXPORT proclodTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/proclod DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROCLOD_GENERATED_INCLUDE}/proclod/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/proclod)
set(PROCLOD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/proclod)
install(EXPORT proclodTargets NAMESPACE proclod:: DESTINATION ${PROCLOD_CMAKE_DIR})
configure_package_config_file(cmake/proclodConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/proclodConfig.cmake
                              INSTALL_DESTINATION ${PROCLOD_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/proclodConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/proclodConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/proclodConfigVersion.cmake
        DESTINATION ${PROCLOD_CMAKE_DIR})
# The .pc file finds its prefix from its own folder, so the tree can move.
file(RELATIVE_PATH PROCLOD_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" PROCLOD_PC_TO_PREFIX "${PROCLOD_PC_TO_PREFIX}")
configure_file(cmake/proclod.pc.in ${CMAKE_CURRENT_BINARY_DIR}/proclod.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/proclod.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

file(GLOB PROCLOD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/proclod/*.cpp)
add_executable(proclod_cli ${PROCLOD_CLI_SOURCES})
set_target_properties(proclod_cli PROPERTIES OUTPUT_NAME proclod RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(proclod_cli PRIVATE ${PROCLOD_WARNINGS})
target_link_libraries(proclod_cli PRIVATE proclod_internal CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)

# Generators of the examples' assets and inputs: tools/gen_NAME.cpp -> gen_NAME.
file(GLOB PROCLOD_GENERATORS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/gen_*.cpp)
foreach(gen ${PROCLOD_GENERATORS})
  get_filename_component(gen_name ${gen} NAME_WE)
  add_executable(${gen_name} ${gen})
  target_compile_options(${gen_name} PRIVATE ${PROCLOD_WARNINGS})
  target_link_libraries(${gen_name} PRIVATE glm::glm)
endforeach()

if(PROCLOD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # tests/ROOM/ tests src/ROOM (cli: the CLI; examples: the bundled examples
  # end to end): one test program per folder, its tests labelled with the
  # folder's name (`ctest -L interp`). Shared helpers are tests/*.hpp.
  file(GLOB PROCLOD_STRAY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  if(PROCLOD_STRAY_TESTS)
    message(FATAL_ERROR "tests belong in the folder of the room they test (tests/ROOM/): ${PROCLOD_STRAY_TESTS}")
  endif()
  set(PROCLOD_TEST_FOLDERS ${PROCLOD_ROOMS} cli examples)
  foreach(folder ${PROCLOD_TEST_FOLDERS})
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${folder}/*.cpp)
    if(NOT sources)
      continue()
    endif()
    set(target proclod_tests_${folder})
    add_executable(${target} ${sources})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    target_compile_options(${target} PRIVATE ${PROCLOD_WARNINGS})
    target_compile_definitions(${target} PRIVATE
        PROCLOD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
        PROCLOD_CLI="$<TARGET_FILE:proclod_cli>"
        PROCLOD_GEN_ASSETS="$<TARGET_FILE:gen_assets>")
    target_link_libraries(${target} PRIVATE proclod_internal GTest::gtest_main nlohmann_json::nlohmann_json)
    # The tests run the CLI and the example generators.
    foreach(gen ${PROCLOD_GENERATORS})
      get_filename_component(gen_name ${gen} NAME_WE)
      add_dependencies(${target} ${gen_name})
    endforeach()
    add_dependencies(${target} proclod_cli)
    # Speed is measured in bench/, not asserted in tests; the timeout only
    # turns a hang or an algorithm gone quadratic on the large inputs some
    # tests use into a named failure (the slowest test takes about 20 s
    # under the sanitizers).
    gtest_discover_tests(${target} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${folder} TIMEOUT 120)
  endforeach()
  # Reduced side-by-side benchmarks, so the published numbers cannot silently
  # rot: `ctest -L bench` (they also run with the rest; each takes seconds).
  add_test(NAME bench_house_path
           COMMAND proclod_cli bench ${CMAKE_CURRENT_SOURCE_DIR}/examples/house/house.cga --lot 20x14
                   --config ${CMAKE_CURRENT_SOURCE_DIR}/examples/house/lod_path.toml --frames 0:19
                   --json ${CMAKE_CURRENT_BINARY_DIR}/bench_house_path.json)
  add_test(NAME bench_hotel_path
           COMMAND proclod_cli bench ${CMAKE_CURRENT_SOURCE_DIR}/examples/hotel/hotel.cga --lot 36x20
                   --config ${CMAKE_CURRENT_SOURCE_DIR}/examples/hotel/hotel_path.toml --frames 0:19
                   --json ${CMAKE_CURRENT_BINARY_DIR}/bench_hotel_path.json)
  set_tests_properties(bench_house_path bench_hotel_path PROPERTIES LABELS bench TIMEOUT 300)
  # The rooms' include paths are the layout: a room that includes a room above
  # it does not compile (the control shows the same file compiles where allowed).
  foreach(case "core;TRUE" "lod;FALSE")
    list(GET case 0 room)
    list(GET case 1 must_fail)
    set(name layout_${room}_includes_interp)
    if(must_fail)
      set(name layout_${room}_cannot_include_interp)
    endif()
    add_test(NAME ${name}
             COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -DGLM_ENABLE_EXPERIMENTAL
                     -I${PROCLOD_ROOM_INCLUDES}/${room} -I${PROCLOD_GENERATED_INCLUDE}
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/layout/upward_include.cpp)
    set_tests_properties(${name} PROPERTIES WILL_FAIL ${must_fail} LABELS layout)
  endforeach()
  # The installed tree, used by a project of its own (find_package and
  # pkg-config). Not in sanitizer builds: the consumer is built without them.
  if(NOT PROCLOD_SANITIZE AND NOT PROCLOD_FUZZ)
    add_test(NAME install_consumer
             COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}
                     -DCLI=$<TARGET_FILE:proclod_cli> -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/consumer/run.cmake)
    set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)
  endif()
endif()

if(PROCLOD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB PROCLOD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(PROCLOD_BENCH_SOURCES)
    add_executable(proclod_bench ${PROCLOD_BENCH_SOURCES})
    target_compile_options(proclod_bench PRIVATE ${PROCLOD_WARNINGS})
    target_compile_definitions(proclod_bench PRIVATE PROCLOD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(proclod_bench PRIVATE proclod_internal benchmark::benchmark)
  endif()
endif()

# ---- fuzzing (fuzz/, see fuzz/run.sh) -----------------------------------------
# PROCLOD_FUZZ=ON (clang only) builds every fuzz/fuzz_*.cpp as a libFuzzer target
# with AddressSanitizer and UndefinedBehaviorSanitizer; the library is
# instrumented for coverage, and everything linking it gets the sanitizer
# runtimes. With PROCLOD_SANITIZE too, the test suite builds alongside (the
# coverage instrumentation is inert outside libFuzzer): CI's sanitizer build.
option(PROCLOD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; -fsanitize=fuzzer,address,undefined)" OFF)
if(PROCLOD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PROCLOD_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  set(PROCLOD_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  foreach(room ${PROCLOD_ROOMS})
    target_compile_options(proclod_${room} PRIVATE -fsanitize=fuzzer-no-link ${PROCLOD_FUZZ_SAN})
  endforeach()
  target_link_options(proclod INTERFACE -fsanitize=address,undefined)
  file(GLOB PROCLOD_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  foreach(src ${PROCLOD_FUZZ_SOURCES})
    get_filename_component(fuzz_name ${src} NAME_WE)
    add_executable(${fuzz_name} ${src})
    target_include_directories(${fuzz_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
    target_compile_options(${fuzz_name} PRIVATE -fsanitize=fuzzer ${PROCLOD_FUZZ_SAN})
    target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${fuzz_name} PRIVATE proclod_internal)
  endforeach()
endif()
# ---- end of fuzzing -------------------------------------------------------------
