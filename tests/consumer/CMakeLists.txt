# A game's project: finds the installed pdtrack and links it.
cmake_minimum_required(VERSION 3.22)
project(pdtrack_consumer LANGUAGES CXX)
find_package(pdtrack CONFIG REQUIRED)
add_executable(game main.cpp)
target_link_libraries(game PRIVATE pdtrack::pdtrack)
