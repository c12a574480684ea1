# three.js and its orbit controls come from Debian's libjs-three (version 111) and are embedded into
# every page, so they must be present when tenon is built.
set(TENON_THREE_DIR /usr/share/javascript/three CACHE PATH "Folder of Debian's libjs-three")
set(three_js ${TENON_THREE_DIR}/build/three.min.js)
set(orbit_controls_js ${TENON_THREE_DIR}/examples/js/controls/OrbitControls.js)
foreach(file ${three_js} ${orbit_controls_js})
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "The viewer page embeds three.js from Debian's package libjs-three, and "
      "${file} is missing: install the package (apt-get install libjs-three, or run "
      "scripts/install-deps.sh), or point TENON_THREE_DIR at its folder.")
  endif()
endforeach()

set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(web_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
  OUTPUT ${web_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${web_assets_cpp} -DPAGE=${web}/page.html
          -DSTYLE=${web}/viewer.css -DSCRIPT=${web}/viewer.js -DTHREE=${three_js}
          -DORBIT=${orbit_controls_js} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${web}/page.html ${web}/viewer.css ${web}/viewer.js ${three_js} ${orbit_controls_js}
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding the viewer page and three.js")

tenon_module(viewer
  SOURCES scene_document.cpp playback.cpp page.cpp browser.cpp ${web_assets_cpp}
  DEPENDS tenon::domain tenon::plan tenon::execution nlohmann_json::nlohmann_json)
