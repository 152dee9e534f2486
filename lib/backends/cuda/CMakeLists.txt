# Compiles every per-particle kernel header in a CUDA translation unit (sm_90 + portable PTX).
add_library(mmpsCudaKernelCheck OBJECT KernelCheck.cu)
set_target_properties(mmpsCudaKernelCheck PROPERTIES CUDA_ARCHITECTURES "90-real;90-virtual" CUDA_STANDARD 17)
target_include_directories(mmpsCudaKernelCheck PRIVATE ${CMAKE_SOURCE_DIR}/lib)
target_compile_options(mmpsCudaKernelCheck PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr>)
message(STATUS "mmps: nvcc found, the per-particle kernels are compiled for CUDA (sm_90)")
