# General input/output used by sweeps/, reports/ and cli/: files committed whole or not at all,
# the input files read whole for the parsers of model/ and analysis/ (which open no file),
# checksums of their bytes, and the JSON form of a model's parameters.
add_library(oilc_io
  atomic_file.cc
  input_file.cc
  model_json.cc)
target_link_libraries(oilc_io PUBLIC oilc_analysis nlohmann_json::nlohmann_json)
add_library(oilc::io ALIAS oilc_io)  # the name it has when installed (cmake/oilc_install.cmake)
