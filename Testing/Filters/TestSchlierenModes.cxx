// The filter's outputs of the colour wheel (Colour), the interferometer and
// background-oriented schlieren (ReferenceIrradiance, a PNG background, written
// to SCHLIEREN_TEST_TEMP, a folder CMake names).
#include "FilterTestSupport.h"

#include "vtkDoubleArray.h"
#include "vtkPNGWriter.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtk_zlib.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

// A Gaussian density bump in a 24^3 point grid of +-20 mm.
vtkSmartPointer<vtkImageData> BumpVolume() {
  return schlierentest::BumpVolume<vtkDoubleArray>(24, 20e-3);
}

vtkSmartPointer<vtkSchlierenImageFilter> Filter(vtkImageData* input) {
  auto f = vtkSmartPointer<vtkSchlierenImageFilter>::New();
  f->SetInputData(input);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  f->SetImageResolution(32, 32);
  f->SetAccuracyToDraft();
  return f;
}

vtkDataArray* Array(vtkImageData* film, const char* name) {
  return film->GetPointData()->GetArray(name);
}

void ColourWheel() {
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToSchlieren();
  f->SetCutoffShapeToColourWheel();
  f->SetSourceShapeToCircle();
  f->SetSourceSize(2e-4);
  f->SetColourWheelRadius(2e-4);
  f->Update();
  vtkImageData* film = f->GetOutput(0);
  vtkDataArray* colour = Array(film, "Colour");
  EXPECT_TRUE(colour && colour->GetNumberOfComponents() == 3 &&
              colour->GetNumberOfTuples() == film->GetNumberOfPoints())
      << "Colour: RGB per pixel";
  if (!colour) {
    return;
  }
  double lo = 1, hi = 0, spread = 0;
  for (vtkIdType k = 0; k < colour->GetNumberOfTuples(); ++k) {
    const double* c = colour->GetTuple3(k);
    lo = std::min({lo, c[0], c[1], c[2]});
    hi = std::max({hi, c[0], c[1], c[2]});
    spread = std::max(spread, std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}));
  }
  EXPECT_TRUE(lo >= 0 && hi <= 1) << "Colour in 0 .. 1";
  EXPECT_TRUE(spread > 0.5) << "Colour: saturated hues around the bump";
  // Undisturbed: neutral, the source image's colours averaged around the centre.
  const double* corner = colour->GetTuple3(0);
  EXPECT_TRUE(std::fabs(corner[0] - corner[1]) < 1e-5 && std::fabs(corner[1] - corner[2]) < 1e-5 &&
              corner[0] > 0.5)
      << "Colour: neutral background";
}

void Interferometry() {
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToInterferometry();
  f->Update();
  vtkFloatArray* I = schlierentest::Irradiance(f->GetOutput(0));
  EXPECT_TRUE(I != nullptr) << "Interferometry: Irradiance";
  if (!I) {
    return;
  }
  double lo = 1e300, hi = -1e300;
  for (vtkIdType k = 0; k < I->GetNumberOfTuples(); ++k) {
    lo = std::min(lo, double(I->GetValue(k)));
    hi = std::max(hi, double(I->GetValue(k)));
  }
  EXPECT_TRUE(std::fabs(I->GetValue(0) - 1.0) < 1e-4)
      << "Interferometry: undisturbed light in phase is 1";
  EXPECT_TRUE(lo < 0.2 && hi > 0.9) << "Interferometry: dark and bright fringes over the bump";
  f->SetReferenceTilt(2e-3, 0);
  f->Update();
  EXPECT_TRUE(std::fabs(schlierentest::Irradiance(f->GetOutput(0))->GetValue(0) - 1.0) > 1e-3)
      << "Interferometry: a tilted reference moves the fringes";
}

void Bos(const std::string& image) {
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToBackgroundOrientedSchlieren();
  f->SetBackgroundDistance(0.5);
  f->SetBackgroundImage(image.c_str());
  f->Update();
  vtkImageData* film = f->GetOutput(0);
  vtkDataArray* I = Array(film, "Irradiance");
  vtkDataArray* R = Array(film, "ReferenceIrradiance");
  EXPECT_TRUE(I && R && R->GetNumberOfTuples() == film->GetNumberOfPoints())
      << "BOS: Irradiance and ReferenceIrradiance";
  if (!I || !R) {
    return;
  }
  double differs = 0;
  for (vtkIdType k = 0; k < I->GetNumberOfTuples(); ++k) {
    differs = std::max(differs, std::fabs(I->GetTuple1(k) - R->GetTuple1(k)));
  }
  EXPECT_TRUE(differs > 0.05) << "BOS: the bump moves the background";
  EXPECT_TRUE(std::fabs(I->GetTuple1(0) - R->GetTuple1(0)) < 1e-3) << "BOS: undisturbed corner";
}

// A 4 x 2 grey PNG: the reference shows it stretched over the film.
void BosImage(const std::string& folder) {
  const std::string file = folder + "/background.png";
  vtkNew<vtkImageData> grey;
  grey->SetDimensions(4, 2, 1);
  grey->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  const unsigned char levels[8] = {0, 64, 128, 255, 255, 255, 255, 255};
  for (int k = 0; k < 8; ++k) {
    static_cast<unsigned char*>(grey->GetScalarPointer())[k] = levels[k];
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(file.c_str());
  writer->SetInputData(grey);
  writer->Write();
  Bos(file);
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToBackgroundOrientedSchlieren();
  f->SetBackgroundImage(file.c_str());
  f->SetViewAxisToPlusZ(); // image u, v = x, y
  f->Update();
  vtkDataArray* R = Array(f->GetOutput(0), "ReferenceIrradiance");
  EXPECT_TRUE(R && std::fabs(R->GetTuple1(0) - 0.0) < 1e-6 &&
              std::fabs(R->GetTuple1(31) - 1.0) < 1e-6 &&
              std::fabs(R->GetTuple1(8) - 64.0 / 255.0) < 1e-6)
      << "BOS: the PNG stretched over the film";
}

using Bytes = std::vector<unsigned char>;

Bytes ReadBytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& file, const Bytes& bytes) {
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

void Put32(Bytes& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) {
    out.push_back(static_cast<unsigned char>(v >> s));
  }
}

// One chunk: length, type, data, CRC of type and data.
void Chunk(Bytes& out, const char* type, const Bytes& data) {
  Put32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t from = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  Put32(out, static_cast<std::uint32_t>(crc32(0, out.data() + from, uInt(out.size() - from))));
}

// An 8-bit grey PNG of one level, Adam7-interlaced: each pass's rows (a
// filter byte 0, then its pixels) compressed in one IDAT chunk.
Bytes InterlacedGrey(std::uint32_t w, std::uint32_t h, unsigned char level) {
  Bytes out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  Put32(ihdr, w);
  Put32(ihdr, h);
  ihdr.insert(ihdr.end(), {8, 0, 0, 0, 1});
  Chunk(out, "IHDR", ihdr);
  const int x0[7] = {0, 4, 0, 2, 0, 1, 0}, y0[7] = {0, 0, 4, 0, 2, 0, 1};
  const int dx[7] = {8, 8, 4, 4, 2, 2, 1}, dy[7] = {8, 8, 8, 4, 4, 2, 2};
  Bytes raw;
  for (int p = 0; p < 7; ++p) {
    std::uint32_t cols = 0, rows = 0;
    for (std::uint32_t x = std::uint32_t(x0[p]); x < w; x += std::uint32_t(dx[p])) {
      ++cols;
    }
    for (std::uint32_t y = std::uint32_t(y0[p]); y < h; y += std::uint32_t(dy[p])) {
      ++rows;
    }
    for (std::uint32_t r = 0; cols > 0 && r < rows; ++r) {
      raw.push_back(0);
      raw.insert(raw.end(), cols, level);
    }
  }
  Bytes packed(compressBound(uLong(raw.size())));
  uLongf length = uLongf(packed.size());
  compress(packed.data(), &length, raw.data(), uLong(raw.size()));
  packed.resize(length);
  Chunk(out, "IDAT", packed);
  Chunk(out, "IEND", {});
  return out;
}

// The BOS filter on a background file; it must refuse it naming the file and
// what is wrong, and the process must go on.
void ExpectBackgroundRefused(const std::string& file, const std::vector<std::string>& what) {
  vtkSmartPointer<vtkImageData> input = BumpVolume();
  auto f = Filter(input);
  f->SetModeToBackgroundOrientedSchlieren();
  f->SetBackgroundImage(file.c_str());
  std::vector<std::string> fragments = {"BackgroundImage", file};
  fragments.insert(fragments.end(), what.begin(), what.end());
  SCOPED_TRACE(file);
  schlierentest::ExpectRefused(f, fragments);
}

// Broken PNG files, made from a whole one: libpng takes the process down on
// several of them, so each must be refused before it is read.
void MalformedBackgrounds(const std::string& folder) {
  const std::string whole = folder + "/whole.png";
  vtkNew<vtkImageData> grey;
  grey->SetDimensions(40, 30, 1);
  grey->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* pixels = static_cast<unsigned char*>(grey->GetScalarPointer());
  for (int k = 0; k < 40 * 30; ++k) {
    pixels[k] = static_cast<unsigned char>((k * 37) % 251); // not too compressible
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(whole.c_str());
  writer->SetInputData(grey);
  writer->Write();
  const Bytes png = ReadBytes(whole);
  ASSERT_GT(png.size(), 100u);
  // The first IDAT chunk's data: 8 bytes after the length that precedes "IDAT".
  std::size_t idat = 0;
  for (std::size_t k = 12; k + 4 < png.size() && idat == 0; ++k) {
    if (png[k] == 'I' && png[k + 1] == 'D' && png[k + 2] == 'A' && png[k + 3] == 'T') {
      idat = k + 4;
    }
  }
  ASSERT_GT(idat, 0u);
  const std::uint32_t idatLength = (std::uint32_t(png[idat - 8]) << 24) |
                                   (std::uint32_t(png[idat - 7]) << 16) |
                                   (std::uint32_t(png[idat - 6]) << 8) | png[idat - 5];
  ASSERT_GT(idatLength, 40u);

  const std::string signature = folder + "/signature_only.png";
  WriteBytes(signature, Bytes(png.begin(), png.begin() + 8));
  ExpectBackgroundRefused(signature, {"truncated", "after the signature"});

  const std::string truncated = folder + "/truncated.png";
  WriteBytes(truncated, Bytes(png.begin(), png.begin() + std::ptrdiff_t(idat + idatLength / 2)));
  ExpectBackgroundRefused(truncated, {"truncated", "IDAT chunk"});

  Bytes flipped = png;
  for (std::size_t k = idat + 10; k < idat + 30; ++k) {
    flipped[k] = static_cast<unsigned char>(~flipped[k]);
  }
  const std::string crc = folder + "/flipped_idat.png";
  WriteBytes(crc, flipped);
  ExpectBackgroundRefused(crc, {"corrupt", "IDAT", "CRC"});

  // The same bytes with the CRC made right again: the compressed stream itself
  // must be found broken.
  const std::size_t crcAt = idat + idatLength;
  const uLong fixed = crc32(0, flipped.data() + idat - 4, idatLength + 4);
  for (int s = 0; s < 4; ++s) {
    flipped[crcAt + std::size_t(s)] = static_cast<unsigned char>(fixed >> (24 - 8 * s));
  }
  const std::string stream = folder + "/flipped_idat_crc.png";
  WriteBytes(stream, flipped);
  ExpectBackgroundRefused(stream, {"corrupt", "image data"});

  const std::string text = folder + "/not_a.png";
  WriteBytes(text, Bytes{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'});
  ExpectBackgroundRefused(text, {"not a PNG file"});

  // Past the stated size limit: refused before it is decoded.
  const std::string wide = folder + "/too_wide.png";
  WriteBytes(wide, InterlacedGrey(20000, 1, 0));
  ExpectBackgroundRefused(wide, {"20000 x 1 pixels", "limit of 16384 pixels a side"});

  // A whole file still reads, an interlaced one too (its passes' rows counted).
  const std::string interlaced = folder + "/interlaced.png";
  WriteBytes(interlaced, InterlacedGrey(13, 11, 200));
  for (const std::string& file : {whole, interlaced}) {
    vtkSmartPointer<vtkImageData> input = BumpVolume();
    auto f = Filter(input);
    f->SetModeToBackgroundOrientedSchlieren();
    f->SetBackgroundImage(file.c_str());
    f->SetViewAxisToPlusZ();
    const schlierentest::UpdateErrors errors = schlierentest::UpdateCollectingErrors(f);
    EXPECT_TRUE(errors.Filter.empty()) << file << " reads";
    vtkDataArray* R = Array(f->GetOutput(0), "ReferenceIrradiance");
    EXPECT_TRUE(R != nullptr) << file << ": a reference film";
    if (R && file == interlaced) {
      EXPECT_NEAR(R->GetTuple1(0), 200.0 / 255.0, 1e-6) << "the interlaced grey level";
    }
  }
}

} // namespace

TEST(FilterModes, ColourWheelColoursTheDeflection) {
  ColourWheel();
}
TEST(FilterModes, InterferometryShowsFringes) {
  Interferometry();
}
// The bump's path changes by up to 1.65 waves across a pixel at 32 x 32 and
// 7.3 at 6 x 6: its fringes alias, and the filter says so; at 160 x 160
// (0.33 waves) they are resolved.
TEST(FilterModes, InterferometryWarnsOfAliasedFringes) {
  for (const int side : {160, 32, 6}) {
    vtkSmartPointer<vtkImageData> input = BumpVolume();
    auto f = Filter(input);
    f->SetModeToInterferometry();
    f->SetImageResolution(side, side);
    vtkNew<schlierentest::MessageObserver> warnings;
    f->AddObserver(vtkCommand::WarningEvent, warnings);
    f->Update();
    for (const std::string& m : warnings->Messages) {
      std::cout << side << " x " << side << ": " << m.substr(m.find("): ") + 3) << "\n";
    }
    EXPECT_EQ(warnings->Saw("fringes are aliased"), side < 160) << side << " x " << side;
    if (side < 160) {
      EXPECT_TRUE(warnings->Saw("waves across a pixel") && warnings->Saw("ImageResolution"));
    }
  }
}
TEST(FilterModes, BosShiftsTheGeneratedPattern) {
  Bos("");
}
TEST(FilterModes, BosShiftsABackgroundImage) {
  BosImage(SCHLIEREN_TEST_TEMP);
}
TEST(FilterModes, BosRefusesMalformedPngs) {
  MalformedBackgrounds(SCHLIEREN_TEST_TEMP);
}
