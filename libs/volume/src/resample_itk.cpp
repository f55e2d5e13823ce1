// SPDX-License-Identifier: Apache-2.0 — libs/volume/src/resample_itk.cpp: B-spline and
// windowed-sinc resampling through itk::ResampleImageFilter (the one ITK resampling translation
// unit).
#include "resample_itk.hpp"

#include <algorithm>
#include <string>

#include "itk_bridge.hpp"
#include <itkBSplineInterpolateImageFunction.h>
#include <itkImage.h>
#include <itkResampleImageFilter.h>
#include <itkWindowedSincInterpolateImageFunction.h>

#include <planecast/core/error.hpp>

namespace planecast::volume::detail {

core::Volume itk_resample(const core::Volume& in, const core::Geometry& out,
                          Interpolator interpolator, double pad, int threads) {
    using Image = itk::Image<float, 3>;
    try {
        const Image::Pointer input = wrap<float>(in.geometry(), in.float32().data());
        auto filter = itk::ResampleImageFilter<Image, Image, double>::New();
        filter->SetInput(input);
        // Float coefficients halve the B-spline coefficient image (ITK's default is double)
        using BSpline = itk::BSplineInterpolateImageFunction<Image, double, float>;
        // Hamming-windowed sinc of radius 3 (ITK's default window), zero-flux Neumann boundary
        using Sinc = itk::WindowedSincInterpolateImageFunction<Image, 3>;
        if (interpolator == Interpolator::BSpline) {
            auto bspline = BSpline::New();
            bspline->SetSplineOrder(3);
            bspline->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(threads));
            filter->SetInterpolator(bspline);
        } else if (interpolator == Interpolator::Sinc) {
            filter->SetInterpolator(Sinc::New());
        } else {
            throw Error(Errc::Internal, "itk_resample: only bspline and sinc run through ITK");
        }
        auto grid = Image::New();
        set_geometry(*grid, out);
        filter->SetOutputParametersFromImage(grid);
        filter->SetDefaultPixelValue(static_cast<float>(pad));
        filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(threads));
        filter->GetMultiThreader()->SetMaximumNumberOfThreads(
            static_cast<itk::ThreadIdType>(threads));
        filter->Update();
        core::Volume result = core::Volume::make_float(out);
        const float* src = filter->GetOutput()->GetBufferPointer();
        std::copy(src, src + result.size(), result.float32().begin());
        return result;
    } catch (const itk::ExceptionObject& e) {
        throw Error(Errc::Internal,
                    std::string("ITK resampling failed: ") + one_line(e.GetDescription()));
    }
}

}  // namespace planecast::volume::detail
