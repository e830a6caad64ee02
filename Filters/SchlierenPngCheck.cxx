#include "SchlierenPngCheck.h"

#include "vtk_zlib.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

namespace schlierenvtk {

namespace {

std::uint32_t BigEndian32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

struct Header {
  std::uint32_t width = 0, height = 0;
  int depth = 0, colour = 0, interlace = 0;
};

// Samples per pixel of a colour type, 0 for none PNG defines.
int Channels(int colour) {
  switch (colour) {
  case 0:
    return 1; // grey
  case 2:
    return 3; // RGB
  case 3:
    return 1; // palette index
  case 4:
    return 2; // grey and alpha
  case 6:
    return 4; // RGBA
  default:
    return 0;
  }
}

bool DepthAllowed(int colour, int depth) {
  switch (colour) {
  case 0:
    return depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
  case 3:
    return depth == 1 || depth == 2 || depth == 4 || depth == 8;
  case 2:
  case 4:
  case 6:
    return depth == 8 || depth == 16;
  default:
    return false;
  }
}

std::string HeaderProblem(const Header& h) {
  std::ostringstream why;
  if (h.width == 0 || h.height == 0 || h.width > 0x7fffffffu || h.height > 0x7fffffffu) {
    why << "is corrupt: its header gives a size of " << h.width << " x " << h.height << " pixels";
  } else if (h.width > kPngMaxSide || h.height > kPngMaxSide ||
             std::uint64_t(h.width) * h.height > kPngMaxPixels) {
    why << "is " << h.width << " x " << h.height << " pixels, over the limit of " << kPngMaxSide
        << " pixels a side and " << kPngMaxPixels << " pixels in all; scale the image down";
  } else if (Channels(h.colour) == 0) {
    why << "has colour type " << h.colour << ", which PNG does not define";
  } else if (!DepthAllowed(h.colour, h.depth)) {
    why << "has an unsupported bit depth of " << h.depth << " for its colour type " << h.colour;
  } else if (h.interlace > 1) {
    why << "has interlace method " << h.interlace << ", which PNG does not define";
  }
  return why.str();
}

// The rows of the inflated image data, pass by pass (Adam7 has seven), each
// a filter byte and its pixels.
class RowWalker {
public:
  explicit RowWalker(const Header& h) {
    const std::uint64_t bits = std::uint64_t(Channels(h.colour)) * std::uint64_t(h.depth);
    auto add = [&](std::uint64_t w, std::uint64_t rows) {
      if (w > 0 && rows > 0) {
        this->Passes.push_back({rows, 1 + (w * bits + 7) / 8});
        this->Expected += rows * (1 + (w * bits + 7) / 8);
      }
    };
    if (h.interlace == 0) {
      add(h.width, h.height);
    } else {
      const int x0[7] = {0, 4, 0, 2, 0, 1, 0}, y0[7] = {0, 0, 4, 0, 2, 0, 1};
      const int dx[7] = {8, 8, 4, 4, 2, 2, 1}, dy[7] = {8, 8, 8, 4, 4, 2, 2};
      for (int p = 0; p < 7; ++p) {
        const auto count = [](std::uint64_t n, int start, int step) {
          return n > std::uint64_t(start)
                     ? (n - std::uint64_t(start) + std::uint64_t(step) - 1) / std::uint64_t(step)
                     : 0;
        };
        add(count(h.width, x0[p], dx[p]), count(h.height, y0[p], dy[p]));
      }
    }
  }
  std::uint64_t expected() const { return this->Expected; }
  std::uint64_t seen() const { return this->Seen; }

  // Takes the next inflated bytes; "" or what is wrong with them.
  std::string take(const unsigned char* p, std::size_t n) {
    while (n > 0) {
      if (this->Pass >= this->Passes.size()) {
        this->Seen += n;
        return "is corrupt: it holds more image data than its header's size";
      }
      const PassRows& pass = this->Passes[this->Pass];
      if (this->InRow == 0 && *p > 4) {
        std::ostringstream why;
        why << "is corrupt: image row " << this->Row << " has filter type " << int(*p)
            << " (PNG's are 0 to 4)";
        return why.str();
      }
      const std::uint64_t step = std::min<std::uint64_t>(n, pass.rowBytes - this->InRow);
      p += step;
      n -= std::size_t(step);
      this->Seen += step;
      this->InRow += step;
      if (this->InRow == pass.rowBytes) {
        this->InRow = 0;
        if (++this->Row == pass.rows) {
          this->Row = 0;
          ++this->Pass;
        }
      }
    }
    return "";
  }

private:
  struct PassRows {
    std::uint64_t rows, rowBytes;
  };
  std::vector<PassRows> Passes;
  std::uint64_t Expected = 0, Seen = 0, InRow = 0, Row = 0;
  std::size_t Pass = 0;
};

// The concatenated IDAT data inflated through the row walker.
class ImageData {
public:
  explicit ImageData(const Header& h) : Rows(h) {
    std::memset(&this->Z, 0, sizeof this->Z);
    this->Ready = inflateInit(&this->Z) == Z_OK;
  }
  ~ImageData() {
    if (this->Ready) {
      inflateEnd(&this->Z);
    }
  }
  ImageData(const ImageData&) = delete;
  ImageData& operator=(const ImageData&) = delete;

  // One IDAT chunk's bytes; "" or what is wrong.
  std::string feed(const unsigned char* data, std::uint32_t length) {
    if (!this->Ready) {
      return "could not be checked (zlib did not start)";
    }
    this->Z.next_in = const_cast<unsigned char*>(data);
    this->Z.avail_in = length;
    while (this->Z.avail_in > 0) {
      if (this->Ended) {
        return "is corrupt: data follows the end of its compressed image stream";
      }
      std::array<unsigned char, 1 << 16> out;
      this->Z.next_out = out.data();
      this->Z.avail_out = static_cast<uInt>(out.size());
      const int rc = inflate(&this->Z, Z_NO_FLUSH);
      if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
        return std::string("is corrupt: its compressed image data does not inflate (zlib: ") +
               (this->Z.msg ? this->Z.msg : "error " + std::to_string(rc)) + ")";
      }
      const std::string rows = this->Rows.take(out.data(), out.size() - this->Z.avail_out);
      if (!rows.empty()) {
        return rows;
      }
      this->Ended = rc == Z_STREAM_END;
      if (rc == Z_BUF_ERROR && this->Z.avail_in > 0 && this->Z.avail_out > 0) {
        return "is corrupt: its compressed image data does not inflate";
      }
    }
    return "";
  }

  // After the last IDAT chunk: "" or what is missing.
  std::string finish() {
    if (!this->Ended || this->Rows.seen() < this->Rows.expected()) {
      std::ostringstream why;
      why << "is truncated: its image data ends after " << this->Rows.seen() << " of "
          << this->Rows.expected() << " bytes";
      return why.str();
    }
    return "";
  }

private:
  RowWalker Rows;
  z_stream Z;
  bool Ready = false, Ended = false;
};

bool IsLetter(unsigned char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}

} // namespace

std::string PngProblem(const std::string& fileName) {
  std::ifstream in(fileName, std::ios::binary | std::ios::ate);
  if (!in) {
    return "cannot be opened";
  }
  const std::streamoff size = in.tellg();
  if (size < 0) {
    return "cannot be read";
  }
  if (std::uint64_t(size) > kPngMaxFileBytes) {
    std::ostringstream why;
    why << "is " << size << " bytes, over the limit of " << kPngMaxFileBytes
        << " bytes for a background image; scale the image down";
    return why.str();
  }
  std::vector<unsigned char> file(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(file.data()), size)) {
    return "cannot be read";
  }
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (file.size() < 8 || std::memcmp(file.data(), signature, 8) != 0) {
    return "is not a PNG file (it does not begin with the PNG signature)";
  }
  Header header;
  std::unique_ptr<ImageData> image;
  bool palette = false, idatDone = false;
  std::size_t at = 8;
  for (int chunk = 0;; ++chunk) {
    std::ostringstream why;
    if (file.size() - at < 12) {
      why << "is truncated: it ends at byte " << file.size()
          << (chunk == 0 ? ", after the signature" : "") << ", before its IEND chunk";
      return why.str();
    }
    const unsigned char* p = file.data() + at;
    const std::uint32_t length = BigEndian32(p);
    const std::string type(reinterpret_cast<const char*>(p + 4), 4);
    if (!IsLetter(p[4]) || !IsLetter(p[5]) || !IsLetter(p[6]) || !IsLetter(p[7]) ||
        length > 0x7fffffffu) {
      why << "is corrupt: the chunk at byte " << at << " has no valid type and length";
      return why.str();
    }
    if (std::uint64_t(length) + 12 > file.size() - at) {
      why << "is truncated: its " << type << " chunk at byte " << at << " needs " << length
          << " bytes of data, the file ends " << file.size() - at - 8 << " bytes on";
      return why.str();
    }
    const unsigned char* data = p + 8;
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), p + 4, length + 4);
    if (crc != BigEndian32(data + length)) {
      why << "is corrupt: its " << type << " chunk at byte " << at << " fails its CRC check";
      return why.str();
    }
    at += std::size_t(length) + 12;
    if (chunk == 0) {
      if (type != "IHDR" || length != 13) {
        return "is corrupt: it does not begin with a 13-byte IHDR chunk";
      }
      header.width = BigEndian32(data);
      header.height = BigEndian32(data + 4);
      header.depth = data[8];
      header.colour = data[9];
      header.interlace = data[12];
      if (data[10] != 0 || data[11] != 0) {
        return "is corrupt: its header gives a compression or filter method PNG does not define";
      }
      const std::string bad = HeaderProblem(header);
      if (!bad.empty()) {
        return bad;
      }
      continue;
    }
    if (type == "IHDR") {
      return "is corrupt: it holds a second IHDR chunk";
    }
    if (type == "PLTE") {
      if (image || length == 0 || length % 3 != 0 || length / 3 > 256) {
        return "is corrupt: its PLTE chunk is misplaced or not 1 to 256 colours";
      }
      palette = true;
    } else if (type == "IDAT") {
      if (idatDone) {
        return "is corrupt: its IDAT chunks are not consecutive";
      }
      if (!image) {
        if (header.colour == 3 && !palette) {
          return "is corrupt: it is a palette image with no PLTE chunk before its image data";
        }
        image = std::make_unique<ImageData>(header);
      }
      const std::string bad = image->feed(data, length);
      if (!bad.empty()) {
        return bad;
      }
      continue;
    } else if (type == "IEND") {
      if (!image) {
        return "is corrupt: it holds no image data (IDAT chunk)";
      }
      return image->finish();
    } else if (p[4] >= 'A' && p[4] <= 'Z') {
      return "has a critical chunk '" + type + "' that PNG readers do not know";
    }
    idatDone = idatDone || image != nullptr;
  }
}

} // namespace schlierenvtk
