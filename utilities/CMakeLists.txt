foreach(app mmpsGenerate mmpsDictionary)
  add_executable(${app} ${app}/${app}.cpp)
  target_link_libraries(${app} PRIVATE mmpsLib)
endforeach()
