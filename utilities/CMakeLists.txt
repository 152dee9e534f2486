foreach(app mmpsGenerate mmpsDictionary mmpsBubbles mmpsPressureJump mmpsSample mmpsEnergy mmpsDensityProfile)
  add_executable(${app} ${app}/${app}.cpp)
  target_link_libraries(${app} PRIVATE mmpsLib)
endforeach()
