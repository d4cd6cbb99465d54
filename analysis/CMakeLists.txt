# Analysis: time-frequency spectra of a run's series (the continuous wavelet transform with
# the complex Morlet wavelet, its cone of influence and ridge; docs/wavelets.md). It reads
# only what base/ offers and a CSV; nothing of the solver or the farm.
file(GLOB analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vivfarm_analysis STATIC ${analysis_sources})
# The FFT: FFTW 3 (Debian's libfftw3-dev, found by its pkg-config file; Debian ships no
# working CMake package for it). Only analysis/fft_plan.cpp includes it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
target_link_libraries(vivfarm_analysis PUBLIC vivfarm_base PRIVATE PkgConfig::FFTW3 vivfarm_warnings)
