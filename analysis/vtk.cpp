#include "vtk.hpp"

#include "solver/io/atomic_file.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace spa::analysis {
namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

enum class Section { dataset, points, cells };

struct Array {
  std::string name;
  Section section;
  int ncomp;
  std::size_t ntuples;
  std::vector<double> values;
};

// Bytes per value in BINARY, 0 for a type this reader does not know.
std::size_t type_size(const std::string& type) {
  const std::string t = upper(type);
  if (t == "DOUBLE" || t == "LONG" || t == "UNSIGNED_LONG" || t == "VTKTYPEINT64" ||
      t == "VTKTYPEUINT64" || t == "VTKTYPEFLOAT64" || t == "VTKIDTYPE")
    return 8;
  if (t == "FLOAT" || t == "INT" || t == "UNSIGNED_INT" || t == "VTKTYPEINT32" ||
      t == "VTKTYPEUINT32" || t == "VTKTYPEFLOAT32")
    return 4;
  if (t == "SHORT" || t == "UNSIGNED_SHORT" || t == "VTKTYPEINT16" || t == "VTKTYPEUINT16") return 2;
  if (t == "CHAR" || t == "SIGNED_CHAR" || t == "UNSIGNED_CHAR" || t == "VTKTYPEINT8" ||
      t == "VTKTYPEUINT8")
    return 1;
  return 0;
}

// One big-endian value of the given type, widened to double.
double decode(const unsigned char* p, const std::string& type, std::size_t size) {
  std::uint64_t u = 0;
  for (std::size_t k = 0; k < size; ++k) u = (u << 8) | p[k];  // big-endian by construction
  const std::string t = upper(type);
  const bool is_unsigned = t.starts_with("UNSIGNED") || t.starts_with("VTKTYPEUINT");
  switch (size) {
    case 8:
      if (t == "DOUBLE" || t == "VTKTYPEFLOAT64") return std::bit_cast<double>(u);
      return is_unsigned ? static_cast<double>(u) : static_cast<double>(static_cast<std::int64_t>(u));
    case 4:
      if (t == "FLOAT" || t == "VTKTYPEFLOAT32")
        return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(u)));
      return is_unsigned ? static_cast<double>(static_cast<std::uint32_t>(u))
                         : static_cast<double>(static_cast<std::int32_t>(static_cast<std::uint32_t>(u)));
    case 2:
      return is_unsigned ? static_cast<double>(static_cast<std::uint16_t>(u))
                         : static_cast<double>(static_cast<std::int16_t>(static_cast<std::uint16_t>(u)));
    default:
      return is_unsigned ? static_cast<double>(static_cast<std::uint8_t>(u))
                         : static_cast<double>(static_cast<std::int8_t>(static_cast<std::uint8_t>(u)));
  }
}

class Parser {
 public:
  Parser(std::string path, std::string buf) : path_(std::move(path)), buf_(std::move(buf)) {}

  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(path_ + ": " + what); }

  bool at_end() {
    skip_space();
    return pos_ >= buf_.size();
  }

  // Next whitespace-delimited token, "" at end of file.
  std::string token() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < buf_.size() && !std::isspace(static_cast<unsigned char>(buf_[pos_]))) ++pos_;
    return buf_.substr(start, pos_ - start);
  }

  std::string line() {
    const std::size_t start = pos_;
    const std::size_t nl = buf_.find('\n', pos_);
    pos_ = nl == std::string::npos ? buf_.size() : nl + 1;
    std::string s = buf_.substr(start, pos_ - start);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
  }

  std::size_t pos() const { return pos_; }
  void seek(std::size_t p) { pos_ = p; }

  long long integer(const std::string& what) {
    const std::string t = token();
    long long v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty()) fail("file ends where " + what + " (an integer) was expected");
    if (ec != std::errc() || end != t.data() + t.size())
      fail(what + " is '" + t + "', not an integer");
    return v;
  }

  double number(const std::string& what) {
    const std::string t = token();
    if (t.empty()) fail("file ends where " + what + " (a number) was expected");
    double v = 0.0;
    if (!parse_double(t, v)) fail(what + " is '" + t + "', not a number");
    return v;
  }

  // n values of `type` for the array `what`; binary data starts after the current line.
  std::vector<double> data(std::size_t n, const std::string& type, bool binary, const std::string& what) {
    return binary ? binary_data(n, type, what) : ascii_data(n, what);
  }

 private:
  std::vector<double> binary_data(std::size_t n, const std::string& type, const std::string& what) {
    std::vector<double> out;
    out.reserve(n);
    const std::size_t size = type_size(type);
    if (size == 0) fail(what + " has data type '" + type + "', which this reader does not know");
    line();  // the header line's newline precedes the raw bytes
    const std::size_t have = (buf_.size() - pos_) / size;
    if (have < n) fail_truncated(what, n, have);
    const auto* p = reinterpret_cast<const unsigned char*>(buf_.data() + pos_);
    for (std::size_t k = 0; k < n; ++k) out.push_back(decode(p + k * size, type, size));
    pos_ += n * size;
    return out;
  }

  // Every ASCII value is parsed as a double, so the declared type does not matter.
  std::vector<double> ascii_data(std::size_t n, const std::string& what) {
    std::vector<double> out;
    out.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::string t = token();
      if (t.empty()) fail_truncated(what, n, k);
      double v = 0.0;
      if (!parse_double(t, v))
        fail(what + ": value " + std::to_string(k) + " is '" + t + "', not a number (fewer values than " +
             std::to_string(n) + " before the next keyword?)");
      out.push_back(v);
    }
    return out;
  }

  [[noreturn]] void fail_truncated(const std::string& what, std::size_t n, std::size_t have) const {
    fail("truncated data: " + what + " needs " + std::to_string(n) + " values, the file ends after " +
         std::to_string(have));
  }
  static bool parse_double(const std::string& t, double& v) {
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc() && end == t.data() + t.size()) return true;
    // from_chars refuses a leading '+', which some Fortran writers emit.
    if (!t.empty() && t[0] == '+') return parse_double(t.substr(1), v);
    return false;
  }

  void skip_space() {
    while (pos_ < buf_.size() && std::isspace(static_cast<unsigned char>(buf_[pos_]))) ++pos_;
  }

  std::string path_;
  std::string buf_;
  std::size_t pos_ = 0;
};

bool is_integer_token(const std::string& t) {
  return !t.empty() && std::all_of(t.begin(), t.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

// What the file says: its encoding, the grid, and every attribute array read.
struct Dataset {
  bool binary = false;
  long long dims[3] = {0, 0, 0};
  double origin[3] = {0.0, 0.0, 0.0}, spacing[3] = {1.0, 1.0, 1.0};
  bool have_dims = false;
  std::size_t n_points = 0, n_cells = 0;
  std::vector<Array> arrays;

  // A field must sit in POINT_DATA or CELL_DATA with one tuple per point or cell there; a
  // FIELD array such as TIME, with one value, is not one.
  bool usable(const Array& a) const {
    return a.section != Section::dataset && a.ntuples == (a.section == Section::points ? n_points : n_cells);
  }
};

Parser open_vtk(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return Parser(path, std::move(buf));
}

// The fixed lines before the keyword sections; true for BINARY.
bool read_preamble(Parser& p) {
  const std::string magic = p.line();
  if (!magic.starts_with("# vtk DataFile"))
    p.fail("not a VTK legacy file (first line is '" + magic.substr(0, 40) + "', not '# vtk DataFile Version ...')");
  p.line();  // title
  const std::string fmt = upper(p.token());
  if (fmt != "ASCII" && fmt != "BINARY") p.fail("third line must be ASCII or BINARY, found '" + fmt + "'");
  if (upper(p.token()) != "DATASET") p.fail("expected DATASET after the " + fmt + " line");
  const std::string dataset = upper(p.token());
  if (dataset != "STRUCTURED_POINTS")
    p.fail("dataset is " + dataset + ", not STRUCTURED_POINTS (only regular-grid fields are read)");
  return fmt == "BINARY";
}

// The keyword sections after the preamble, one handler per keyword. Attribute arrays belong
// to the POINT_DATA or CELL_DATA section last opened.
class DatasetReader {
 public:
  DatasetReader(Parser& p, bool binary) : p_(p) { d_.binary = binary; }

  Dataset read() {
    while (!p_.at_end()) keyword(upper(p_.token()));
    if (!d_.have_dims) p_.fail("no DIMENSIONS line");
    return std::move(d_);
  }

 private:
  void keyword(const std::string& kw) {
    if (kw == "DIMENSIONS") dimensions();
    else if (kw == "ORIGIN") triple(kw, d_.origin);
    else if (kw == "SPACING" || kw == "ASPECT_RATIO") triple(kw, d_.spacing);
    else if (kw == "POINT_DATA" || kw == "CELL_DATA") open_section(kw);
    else if (kw == "FIELD") field();
    else if (kw == "SCALARS") scalars();
    else if (kw == "LOOKUP_TABLE") lookup_table();
    else if (kw == "COLOR_SCALARS") color_scalars();
    else if (kw == "VECTORS" || kw == "NORMALS" || kw == "TENSORS" || kw == "TENSORS6") vectors(kw);
    else if (kw == "TEXTURE_COORDINATES") texture_coordinates(kw);
    else if (kw == "METADATA") metadata();
    else p_.fail("unexpected keyword '" + kw + "'");
  }

  std::string dims_text() const {
    return std::to_string(d_.dims[0]) + " " + std::to_string(d_.dims[1]) + " " + std::to_string(d_.dims[2]);
  }

  void dimensions() {
    for (int a = 0; a < 3; ++a) d_.dims[a] = p_.integer("DIMENSIONS entry " + std::to_string(a + 1));
    if (d_.dims[0] < 1 || d_.dims[1] < 1 || d_.dims[2] < 1)
      p_.fail("DIMENSIONS " + dims_text() + " must all be at least 1");
    if (d_.dims[2] != 1) p_.fail("DIMENSIONS " + dims_text() + ": only 2D fields (third dimension 1) are read");
    d_.have_dims = true;
    d_.n_points = static_cast<std::size_t>(d_.dims[0] * d_.dims[1]);
    d_.n_cells = static_cast<std::size_t>(std::max(d_.dims[0] - 1, 1LL) * std::max(d_.dims[1] - 1, 1LL));
  }

  void triple(const std::string& kw, double (&v)[3]) {
    for (int a = 0; a < 3; ++a) v[a] = p_.number(kw + " entry " + std::to_string(a + 1));
  }

  void open_section(const std::string& kw) {
    if (!d_.have_dims) p_.fail(kw + " appears before DIMENSIONS");
    const long long n = p_.integer(kw + " count");
    const bool pts = kw == "POINT_DATA";
    const std::size_t expect = pts ? d_.n_points : d_.n_cells;
    if (n < 0 || static_cast<std::size_t>(n) != expect)
      p_.fail(kw + " " + std::to_string(n) + " does not match DIMENSIONS " + dims_text() + ", which implies " +
              std::to_string(expect) + (pts ? " points" : " cells"));
    section_ = pts ? Section::points : Section::cells;
    section_n_ = expect;
  }

  void need_section(const std::string& kw) const {
    if (section_ == Section::dataset) p_.fail(kw + " appears before POINT_DATA or CELL_DATA");
  }

  std::vector<double> data(std::size_t n, const std::string& type, const std::string& what) {
    return p_.data(n, type, d_.binary, what);
  }

  // LOOKUP_TABLE and COLOR_SCALARS hold colours: one byte each in BINARY, a float in ASCII.
  std::string skipped_type() const { return d_.binary ? "unsigned_char" : "float"; }

  void field() {
    const std::string fname = p_.token();
    const long long narr = p_.integer("FIELD " + fname + " array count");
    for (long long a = 0; a < narr; ++a) {
      const std::string name = p_.token();
      if (name.empty()) p_.fail("truncated: FIELD " + fname + " promises " + std::to_string(narr) + " arrays");
      const long long ncomp = p_.integer("number of components of FIELD array " + name);
      const long long ntup = p_.integer("number of tuples of FIELD array " + name);
      const std::string type = p_.token();
      if (ncomp < 1 || ntup < 0) p_.fail("FIELD array " + name + " has a bad size");
      const std::size_t n = static_cast<std::size_t>(ncomp * ntup);
      Array arr{name, section_, static_cast<int>(ncomp), static_cast<std::size_t>(ntup),
                data(n, type, "FIELD array " + name)};
      d_.arrays.push_back(std::move(arr));
    }
  }

  void scalars() {
    need_section("SCALARS");
    const std::string name = p_.token();
    const std::string type = p_.token();
    int ncomp = 1;
    std::size_t mark = p_.pos();
    const std::string next = p_.token();
    if (is_integer_token(next)) {
      ncomp = std::stoi(next);
      mark = p_.pos();
    } else {
      p_.seek(mark);
    }
    if (upper(p_.token()) == "LOOKUP_TABLE") {
      p_.token();  // table name; "default" or a table given later in the file
    } else {
      p_.seek(mark);  // LOOKUP_TABLE is optional to vtkDataReader as well
    }
    Array arr{name, section_, ncomp, section_n_,
              data(section_n_ * static_cast<std::size_t>(ncomp), type, "SCALARS " + name)};
    d_.arrays.push_back(std::move(arr));
  }

  void lookup_table() {
    const std::string name = p_.token();
    const long long size = p_.integer("LOOKUP_TABLE " + name + " size");
    data(static_cast<std::size_t>(4 * size), skipped_type(), "LOOKUP_TABLE " + name);
  }

  void color_scalars() {
    need_section("COLOR_SCALARS");
    const std::string name = p_.token();
    const long long nv = p_.integer("COLOR_SCALARS " + name + " component count");
    data(section_n_ * static_cast<std::size_t>(nv), skipped_type(), "COLOR_SCALARS " + name);
  }

  void vectors(const std::string& kw) {
    need_section(kw);
    const std::string name = p_.token();
    const std::string type = p_.token();
    const std::size_t per = kw == "TENSORS" ? 9 : kw == "TENSORS6" ? 6 : 3;
    data(section_n_ * per, type, kw + " " + name);
  }

  void texture_coordinates(const std::string& kw) {
    need_section(kw);
    const std::string name = p_.token();
    const long long dim = p_.integer("TEXTURE_COORDINATES " + name + " dimension");
    const std::string type = p_.token();
    data(section_n_ * static_cast<std::size_t>(dim), type, kw + " " + name);
  }

  // VTK >= 9 writes METADATA blocks (component names, information keys) closed by an
  // empty line; nothing in them changes the values.
  void metadata() {
    p_.line();
    while (!p_.at_end()) {
      const std::size_t mark = p_.pos();
      const std::string l = p_.line();
      if (l.find_first_not_of(" \t\r") == std::string::npos) break;
      const std::string first = upper(l.substr(0, l.find(' ')));
      if (first == "SCALARS" || first == "FIELD" || first == "POINT_DATA" || first == "CELL_DATA" ||
          first == "VECTORS") {
        p_.seek(mark);
        break;
      }
    }
  }

  Parser& p_;
  Dataset d_;
  Section section_ = Section::dataset;
  std::size_t section_n_ = 0;
};

// The first one-value FIELD array named TIME (any case), as ParaView writes the time.
std::optional<double> snapshot_time(const std::vector<Array>& arrays) {
  for (const Array& a : arrays)
    if (upper(a.name) == "TIME" && a.values.size() == 1) return a.values[0];
  return std::nullopt;
}

// The array asked for, or with none asked for the first present of the default names; the
// failure lists what the file does hold.
const Array& choose_array(const Parser& p, const Dataset& d, const std::string& field) {
  const std::vector<std::string> wanted =
      field.empty() ? std::vector<std::string>{"voidage", "EP_G", "voidfraction"} : std::vector<std::string>{field};
  for (const std::string& w : wanted)
    for (const Array& a : d.arrays)
      if (d.usable(a) && a.name == w) {
        if (a.ncomp != 1)
          p.fail("field " + a.name + " has " + std::to_string(a.ncomp) +
                 " components; only one-component (scalar) fields are read");
        return a;
      }
  std::string present;
  for (const Array& a : d.arrays)
    if (d.usable(a))
      present += (present.empty() ? "" : ", ") + a.name + (a.section == Section::points ? " (points)" : " (cells)");
  std::string asked;
  for (const std::string& w : wanted) asked += (asked.empty() ? "" : ", ") + w;
  p.fail("no field " + asked + (field.empty() ? " (the default names)" : "") + "; fields present: " +
         (present.empty() ? "none" : present));
}

// The array's samples with their positions: cell data sits at the cell centres.
ScalarField sampled_field(const Dataset& d, const Array& a) {
  ScalarField f;
  const bool cells = a.section == Section::cells;
  f.location = cells ? Location::cells : Location::points;
  // A dimension of 1 is flat: one sample, no half-cell shift.
  const auto count = [&](int k) { return cells && d.dims[k] > 1 ? d.dims[k] - 1 : d.dims[k]; };
  const auto first = [&](int k) { return cells && d.dims[k] > 1 ? d.origin[k] + 0.5 * d.spacing[k] : d.origin[k]; };
  f.nx = static_cast<int>(count(0));
  f.ny = static_cast<int>(count(1));
  f.x0 = first(0);
  f.y0 = first(1);
  f.dx = d.spacing[0];
  f.dy = d.spacing[1];
  f.values = a.values;
  f.name = a.name;
  return f;
}

}  // namespace

ScalarField read_vtk_scalar(const std::string& path, const std::string& field) {
  Parser p = open_vtk(path);
  const bool binary = read_preamble(p);
  const Dataset d = DatasetReader(p, binary).read();
  ScalarField f = sampled_field(d, choose_array(p, d, field));
  f.time = snapshot_time(d.arrays);
  return f;
}

void write_vtk_scalar(const std::string& path, const ScalarField& f, bool binary) {
  if (f.nx < 1 || f.ny < 1 || f.values.size() != static_cast<std::size_t>(f.nx) * f.ny)
    throw std::invalid_argument(path + ": field is " + std::to_string(f.nx) + " x " + std::to_string(f.ny) +
                                " but holds " + std::to_string(f.values.size()) + " values");
  if (f.name.empty() || std::any_of(f.name.begin(), f.name.end(), [](char c) {
        return std::isspace(static_cast<unsigned char>(c));
      }))
    throw std::invalid_argument(path + ": field name '" + f.name + "' must be non-empty without whitespace");
  if (!(f.dx > 0.0) || !(f.dy > 0.0))
    throw std::invalid_argument(path + ": spacing dx, dy must be positive");

  {
    std::ostringstream out(std::ios::binary);
    out.precision(std::numeric_limits<double>::max_digits10);
    const bool cells = f.location == Location::cells;
    // Cell samples are cell centres, so the points sit half a spacing further out.
    const double ox = cells ? f.x0 - 0.5 * f.dx : f.x0;
    const double oy = cells ? f.y0 - 0.5 * f.dy : f.y0;
    out << "# vtk DataFile Version 3.0\n"
        << "spa-validate " << f.name << "\n"
        << (binary ? "BINARY\n" : "ASCII\n")
        << "DATASET STRUCTURED_POINTS\n"
        << "DIMENSIONS " << (cells ? f.nx + 1 : f.nx) << ' ' << (cells ? f.ny + 1 : f.ny) << " 1\n"
        << "ORIGIN " << ox << ' ' << oy << " 0\n"
        << "SPACING " << f.dx << ' ' << f.dy << " 1\n";
    auto put = [&](double v) {
      if (binary) {
        std::uint64_t u = std::bit_cast<std::uint64_t>(v);
        unsigned char b[8];
        for (int k = 7; k >= 0; --k, u >>= 8) b[k] = static_cast<unsigned char>(u & 0xff);
        out.write(reinterpret_cast<const char*>(b), 8);
      } else {
        out << v << '\n';
      }
    };
    if (f.time) {
      out << "FIELD FieldData 1\nTIME 1 1 double\n";
      put(*f.time);
      if (binary) out << '\n';
    }
    out << (cells ? "CELL_DATA " : "POINT_DATA ") << f.values.size() << '\n'
        << "SCALARS " << f.name << " double 1\nLOOKUP_TABLE default\n";
    for (double v : f.values) put(v);
    if (binary) out << '\n';
    io::write_file_atomically(path, out.str());
  }
}

}  // namespace spa::analysis
