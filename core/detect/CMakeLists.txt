# OpenSSL's libcrypto (Debian's libssl-dev) computes the sha256 of model files: a vetted digest.
find_package(OpenSSL REQUIRED)
add_library(blindnav_detect decoders.cpp model_manifest.cpp detector.cpp)
target_link_libraries(blindnav_detect PUBLIC blindnav_common opencv_core opencv_dnn
                      PRIVATE opencv_imgproc OpenSSL::Crypto nlohmann_json::nlohmann_json)
