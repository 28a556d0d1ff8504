target_sources(edubpt_lib PRIVATE camera.cpp)
