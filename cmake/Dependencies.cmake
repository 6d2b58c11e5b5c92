# System packages only (Debian bookworm), installed by tools/install-deps.sh.
find_package(PkgConfig REQUIRED)
# Double-precision Bullet: CMake's own FindBullet finds the float build only.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
