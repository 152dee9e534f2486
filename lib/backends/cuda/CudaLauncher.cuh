// The CUDA backend's launcher and device memory: the GPU counterpart of CpuLauncher.hpp. A per-particle
// function f(i) written once (MMPS_HD functions, [=] __device__ lambdas around them) runs as one thread per particle.
#pragma once
#include "core/Error.hpp"

#include <cuda_runtime.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace mmps::cuda {

inline void check(cudaError_t e, const char* what) {
    if (e != cudaSuccess) throw SolverError(std::string("CUDA error in ") + what + ": " + cudaGetErrorString(e));
}

template <class F>
__global__ void forEachKernel(int n, F f) {
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < n) f(i);
}

template <class F>
void forEachParticle(int n, F f) {
    if (n <= 0) return;
    constexpr int block = 128;
    forEachKernel<<<(n + block - 1) / block, block>>>(n, f);
    check(cudaGetLastError(), "a kernel launch");
}

// The launcher as an object, for the functions that take one (computeCurvature): a named type, because nvcc
// does not let a lambda's local type carry extended lambdas.
struct Launcher {
    template <class F>
    void operator()(int n, F f) const { forEachParticle(n, f); }
};

// An array in device memory; grows, never shrinks (no allocation per step).
template <class T>
class DeviceArray {
public:
    DeviceArray() = default;
    ~DeviceArray() { release(); }
    DeviceArray(const DeviceArray&) = delete;
    DeviceArray& operator=(const DeviceArray&) = delete;

    void resize(std::size_t n) {
        if (n > capacity_) {
            release();
            check(cudaMalloc(reinterpret_cast<void**>(&p_), n * sizeof(T)), "cudaMalloc");
            capacity_ = n;
        }
        size_ = n;
    }
    void upload(const std::vector<T>& h) {
        resize(h.size());
        if (size_) check(cudaMemcpy(p_, h.data(), bytes(), cudaMemcpyHostToDevice), "upload");
    }
    void download(std::vector<T>& h) const {
        h.resize(size_);
        if (size_) check(cudaMemcpy(h.data(), p_, bytes(), cudaMemcpyDeviceToHost), "download");
    }
    void swap(DeviceArray& o) {
        std::swap(p_, o.p_), std::swap(size_, o.size_), std::swap(capacity_, o.capacity_);
    }
    T* data() { return p_; }
    const T* data() const { return p_; }
    std::size_t size() const { return size_; }
    std::size_t bytes() const { return size_ * sizeof(T); }

private:
    void release() {
        if (p_) cudaFree(p_);
        p_ = nullptr, capacity_ = size_ = 0;
    }
    T* p_ = nullptr;
    std::size_t size_ = 0, capacity_ = 0;
};

} // namespace mmps::cuda
