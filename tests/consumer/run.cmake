# ctest install_consumer: installs the built tree into BUILD/consumer-install,
# builds tests/consumer against it with find_package(proclod) and again with
# pkg-config, runs both on the house, and checks their frame against the CLI's.
# cmake -DSOURCE_DIR=... -DBUILD_DIR=... -DCLI=... -DGENERATOR=... -P run.cmake
set(prefix ${BUILD_DIR}/consumer-install)
set(work ${BUILD_DIR}/consumer-build)
file(REMOVE_RECURSE ${prefix} ${work})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/proclod/proclod.hpp include/proclod/version.hpp lib/libproclod.a
          lib/cmake/proclod/proclodConfig.cmake lib/cmake/proclod/proclodConfigVersion.cmake lib/pkgconfig/proclod.pc)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
# Internal headers stay internal.
file(GLOB_RECURSE installed_headers RELATIVE ${prefix}/include ${prefix}/include/*)
foreach(h ${installed_headers})
  if(NOT h MATCHES "^proclod/[a-z_]+\\.hpp$")
    message(FATAL_ERROR "unexpected installed header ${h}")
  endif()
endforeach()

set(rules ${SOURCE_DIR}/examples/house/house.cga)
set(config ${SOURCE_DIR}/examples/house/lod.toml)

# find_package(proclod)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${work}/cmake -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX})
run(${CMAKE_COMMAND} --build ${work}/cmake)
run(${work}/cmake/consumer ${rules} ${config})
set(cmake_out "${out}")

# pkg-config
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
run(${PKG_CONFIG} --cflags --libs --static proclod)
separate_arguments(pc_flags UNIX_COMMAND "${out}")
run(${CXX} -std=c++20 -O1 ${SOURCE_DIR}/tests/consumer/consumer.cpp ${pc_flags} -o ${work}/consumer_pc)
run(${work}/consumer_pc ${rules} ${config})
if(NOT out STREQUAL cmake_out)
  message(FATAL_ERROR "the pkg-config build printed\n${out}\nthe CMake build\n${cmake_out}")
endif()

# The same frame as `proclod lod`.
run(${CLI} lod ${rules} --lot 20x14 --config ${config} --no-cache --stats ${work}/lod.json)
file(READ ${work}/lod.json stats)
string(JSON cli_tris GET "${stats}" lod frames 0 triangles)
string(JSON cli_groups GET "${stats}" lod frames 0 groups)
string(REGEX MATCH "frame_triangles=([0-9]+)" _ "${cmake_out}")
set(tris ${CMAKE_MATCH_1})
string(REGEX MATCH "groups=([0-9]+)" _ "${cmake_out}")
set(groups ${CMAKE_MATCH_1})
if(NOT tris EQUAL cli_tris OR NOT groups EQUAL cli_groups)
  message(FATAL_ERROR "consumer frame: ${tris} triangles, ${groups} groups; proclod lod: ${cli_tris}, ${cli_groups}")
endif()
message(STATUS "consumer: ${cmake_out}")
