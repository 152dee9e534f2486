add_executable(mmpsSolver mmpsSolver/mmpsSolver.cpp)
target_link_libraries(mmpsSolver PRIVATE mmpsLib)
