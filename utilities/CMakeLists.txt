foreach(app mmpsGenerate mmpsDictionary mmpsBubbles)
  add_executable(${app} ${app}/${app}.cpp)
  target_link_libraries(${app} PRIVATE mmpsLib)
endforeach()
