// libFuzzer target: the particle-file reader (T/particles.vtu) on arbitrary bytes, in 2D and 3D.
// Success or an InputError naming the file are the only acceptable outcomes.
#include "core/Error.hpp"
#include "output/ParticleIO.hpp"

#include <vtkObject.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string file =
        (fs::temp_directory_path() / ("mmpsFuzzVtu." + std::to_string(getpid()) + ".vtu")).string();
    vtkObject::GlobalWarningDisplayOff();
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    for (int dim = 2; dim <= 3; ++dim) {
        try {
            double t = 0;
            if (dim == 2) mmps::readParticles<2>(file, &t);
            else mmps::readParticles<3>(file, &t);
        } catch (const mmps::InputError&) {
        }
    }
    return 0;
}
