# The CUDA backend (DeviceStep.cu): sm_90 (H100/H200) plus PTX for other devices. Extended lambdas let one
# [=] __host__ __device__ body serve both launchers; FMA contraction is off so that the device computes the
# same products and sums as the CPU (the gpu test compares them).
add_library(mmpsCuda OBJECT DeviceStep.cu)
set_target_properties(mmpsCuda PROPERTIES CUDA_ARCHITECTURES "90-real;90-virtual" CUDA_STANDARD 17
                                          POSITION_INDEPENDENT_CODE ON)
target_include_directories(mmpsCuda PRIVATE ${CMAKE_SOURCE_DIR}/lib ${CMAKE_BINARY_DIR}/generated)
target_compile_options(mmpsCuda PRIVATE --extended-lambda --expt-relaxed-constexpr -fmad=false)
