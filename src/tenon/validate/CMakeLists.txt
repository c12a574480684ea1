tenon_module(validate
  SOURCES validate.cpp
  DEPENDS tenon::io)
