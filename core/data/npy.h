#pragma once
// NumPy .npy files: reader for format versions 1.0/2.0/3.0, dtypes float32/float64 (and uint8 for
// masks), both byte orders, C and Fortran order; writer for C-order little-endian float32 and
// uint8. Large native-layout files are memory-mapped instead of copied.

#include "common/expected.h"

#include <QString>

#include <cstdint>
#include <memory>
#include <vector>

namespace xtas {

enum class NpyDType { Float32, Float64, UInt8 };

struct NpyHeader {
    int major = 1;
    int minor = 0;
    NpyDType dtype = NpyDType::Float32;
    bool bigEndian = false;
    bool fortranOrder = false;
    std::vector<std::int64_t> shape;
    std::int64_t dataOffset = 0; // bytes from the start of the file to the first element
    std::int64_t elementCount() const;
    int itemSize() const;
};

// Parses the header at the start of `bytes` (which must hold at least the whole header).
// Errors name `fileName` and what is wrong: bad magic, unsupported version, truncated header,
// malformed dictionary, unsupported dtype.
Expected<NpyHeader> parseNpyHeader(const QByteArray &bytes, const QString &fileName);
// Reads only the header of a file (cheap: for shape checks).
Expected<NpyHeader> readNpyHeader(const QString &path);

// A rows x cols float32 matrix in C (row-major) order. Copies share the storage; the storage is
// either owned memory or a read-only memory map of a .npy file (kept open while any copy lives).
class FloatMatrix {
public:
    FloatMatrix() = default;
    FloatMatrix(int rows, int cols, float fill = 0.0f);

    int rows() const { return m_rows; }
    int cols() const { return m_cols; }
    bool isEmpty() const { return m_rows == 0 || m_cols == 0; }
    const float *data() const { return m_data; }
    const float *row(int r) const { return m_data + std::int64_t(r) * m_cols; }
    float at(int r, int c) const { return m_data[std::int64_t(r) * m_cols + c]; }
    bool isMapped() const { return m_mapped; }

    // Writable access; a mapped or shared matrix is copied first.
    float *mutableData();
    void set(int r, int c, float v) { mutableData()[std::int64_t(r) * m_cols + c] = v; }

private:
    friend struct NpyMatrixAccess;
    int m_rows = 0;
    int m_cols = 0;
    std::shared_ptr<void> m_owner;
    const float *m_data = nullptr;
    bool m_mapped = false;
};

struct NpyReadOptions {
    // Files at least this large whose layout is already little-endian float32 C order are
    // memory-mapped rather than read.
    std::int64_t mapThresholdBytes = 1 << 20;
};

// Reads a rank-2 float32/float64 array (any byte order, C or Fortran order) as float32 C order.
// Errors name the file: missing, truncated (expected vs actual bytes), bad header, wrong dtype,
// wrong rank.
Expected<FloatMatrix> readNpyMatrix(const QString &path, const NpyReadOptions &options = {});

// A rank-2 uint8 array (e.g. conformal set membership, C x T), C order.
struct ByteMatrix {
    int rows = 0;
    int cols = 0;
    std::vector<std::uint8_t> data;
    std::uint8_t at(int r, int c) const { return data[std::size_t(r) * cols + c]; }
};
Expected<ByteMatrix> readNpyByteMatrix(const QString &path);

// Writers produce format 1.0 (2.0 when the header needs it), little-endian, C order, header
// padded to a multiple of 64 bytes as NumPy does; the file is written atomically.
Expected<void> writeNpy(const QString &path, const FloatMatrix &matrix);
Expected<void> writeNpy(const QString &path, const ByteMatrix &matrix);

} // namespace xtas
