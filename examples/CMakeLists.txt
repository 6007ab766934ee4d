add_executable(cairn_optimize tools/cairn_optimize.cc)
target_link_libraries(cairn_optimize PRIVATE cairn::cairn gflags glog::glog)
install(TARGETS cairn_optimize RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
