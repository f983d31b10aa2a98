# A program outside the wetcloth tree that uses the installed material package, as a porter's
# project would:
#   cmake --install <wetcloth build> --prefix P
#   cmake -S examples/material_consumer -B B -DCMAKE_PREFIX_PATH=P && cmake --build B
# It needs GLM and Highway (found by the package's config) and nothing else of wetcloth.
cmake_minimum_required(VERSION 3.25)
project(wetcloth_material_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(wetcloth 0.1 REQUIRED)

add_executable(material_consumer main.cpp)
target_link_libraries(material_consumer PRIVATE wetcloth::material)
