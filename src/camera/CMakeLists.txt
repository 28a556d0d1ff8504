target_sources(edubpt_lib PRIVATE camera.cpp)
edubpt_chapter_program(camera demo.cpp)
