# Unit tests (Catch2), label "unit"; validation cases (case templates at a coarse spacing), label "validation".
include(Catch)
file(GLOB unitSources ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(mmpsUnitTests ${unitSources} unit/main.cxx)
target_link_libraries(mmpsUnitTests PRIVATE mmpsLib Catch2::Catch2)
target_include_directories(mmpsUnitTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
catch_discover_tests(mmpsUnitTests PROPERTIES LABELS unit)

add_subdirectory(validation)
