# A program built against an installed proclod, as a user's project would be:
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=INSTALL_PREFIX
cmake_minimum_required(VERSION 3.22)
project(proclod_consumer LANGUAGES CXX)

find_package(proclod 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE proclod::proclod)
