// A build without nvcc has no CUDA backend: deviceAvailable() says so, and the solver never creates a
// DeviceStep (backend: cuda stops at start, auto runs on the CPU). The members exist only for the linker.
#include "backends/cuda/DeviceStep.hpp"

#include "core/Error.hpp"

namespace mmps::cuda {

bool deviceAvailable(std::string& description) {
    description = "this build has no CUDA backend (nvcc was not found when it was configured)";
    return false;
}

namespace {
[[noreturn]] void noBackend() { throw SolverError("this build has no CUDA backend; use backend: cpu in system/controlDict"); }
} // namespace

template <int D>
struct DeviceState {};

template <int D>
DeviceStep<D>::DeviceStep(const DeviceStepSetup<D>&, const ParticleSet<D>&) { noBackend(); }
template <int D>
DeviceStep<D>::~DeviceStep() = default;
template <int D>
DeviceStepReport DeviceStep<D>::advance(double, bool) { noBackend(); }
template <int D>
double DeviceStep<D>::maxSpeed() const { noBackend(); }
template <int D>
DeviceStability DeviceStep<D>::stability() { noBackend(); }
template <int D>
void DeviceStep<D>::download(ParticleSet<D>&, std::vector<double>*, std::vector<double>*, std::vector<double>*,
                             std::vector<char>*) const { noBackend(); }
template <int D>
void DeviceStep<D>::keepGood() { noBackend(); }
template <int D>
void DeviceStep<D>::downloadGood(ParticleSet<D>&) const { noBackend(); }

template class DeviceStep<2>;
template class DeviceStep<3>;

} // namespace mmps::cuda
