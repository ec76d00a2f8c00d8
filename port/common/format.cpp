// The printf subset of sidestep::port (see port.hpp): no heap, no locale, no libc stdio, so that a
// bare-metal image prints its figures without pulling in newlib's printf (which allocates).
#include <cmath>
#include <cstddef>

#include "sidestep_port/port.hpp"

namespace sidestep::port {
namespace {

class Sink {
 public:
  Sink(char* buf, std::uint32_t size) : buf_(buf), size_(size) {}
  void put(char c) {
    if (size_ > 0 && len_ + 1 < size_) buf_[len_++] = c;
  }
  void put(const char* s) {
    while (*s != '\0') put(*s++);
  }
  int finish() {
    if (size_ > 0) buf_[len_] = '\0';
    return static_cast<int>(len_);
  }

 private:
  char* buf_;
  std::uint32_t size_;
  std::uint32_t len_ = 0;
};

struct Spec {
  bool left = false;   // '-'
  bool zero = false;   // '0'
  bool plus = false;   // '+': a sign on non-negative numbers too (d, i, f, e)
  int width = 0;
  int precision = -1;  // -1: not given
};

// Writes body (already formatted, sign included) padded to the spec's width.
void emit_padded(Sink& out, const Spec& spec, const char* sign, const char* digits, int length) {
  int sign_length = 0;
  while (sign[sign_length] != '\0') ++sign_length;
  int pad = spec.width - length - sign_length;
  if (!spec.left && !spec.zero)
    for (; pad > 0; --pad) out.put(' ');
  out.put(sign);
  if (!spec.left && spec.zero)
    for (; pad > 0; --pad) out.put('0');
  for (int i = 0; i < length; ++i) out.put(digits[i]);
  for (; pad > 0; --pad) out.put(' ');
}

// Digits of v in base 10 or 16, most significant first, into buf (at least 24 chars).
int unsigned_digits(std::uint64_t v, unsigned base, char* buf) {
  char tmp[24];
  int n = 0;
  do {
    const unsigned d = static_cast<unsigned>(v % base);
    tmp[n++] = static_cast<char>(d < 10 ? '0' + d : 'a' + (d - 10));
    v /= base;
  } while (v != 0);
  for (int i = 0; i < n; ++i) buf[i] = tmp[n - 1 - i];
  return n;
}

void emit_integer(Sink& out, const Spec& spec, bool negative, std::uint64_t magnitude,
                  unsigned base) {
  char digits[24];
  const int n = unsigned_digits(magnitude, base, digits);
  emit_padded(out, spec, negative ? "-" : spec.plus ? "+" : "", digits, n);
}

std::uint64_t pow10_u64(int n) {
  std::uint64_t p = 1;
  for (int i = 0; i < n; ++i) p *= 10;
  return p;
}

// 10^n as a double, exact for 0 <= n <= 22.
double pow10_double(int n) {
  double p = 1.0;
  for (int i = 0; i < n; ++i) p *= 10.0;
  return p;
}

// v / 10^k with one rounding (|k| <= 22: the power itself is exact).
double scale_down(double v, int k) { return k >= 0 ? v / pow10_double(k) : v * pow10_double(-k); }

// Appends the p decimal digits of f (zero-padded on the left), after a '.'.
int append_fraction(char* buf, int at, std::uint64_t f, int p) {
  if (p == 0) return at;
  buf[at++] = '.';
  char digits[24];
  const int n = unsigned_digits(f, 10, digits);
  for (int i = n; i < p; ++i) buf[at++] = '0';
  for (int i = 0; i < n; ++i) buf[at++] = digits[i];
  return at;
}

// x >= 0 to the nearest integer, halves up. Not (x + 0.5) truncated: that sum rounds up itself
// for the double just below 0.5.
std::uint64_t round_half_up(double x) {
  std::uint64_t r = static_cast<std::uint64_t>(x);
  if (x - static_cast<double>(r) >= 0.5) ++r;
  return r;
}

void emit_double(Sink& out, Spec spec, double v, char conversion) {
  const bool negative = std::signbit(v);
  if (negative) v = -v;
  const char* sign = negative ? "-" : spec.plus ? "+" : "";
  if (!std::isfinite(v)) spec.zero = false;
  if (std::isnan(v)) return emit_padded(out, spec, "", "nan", 3);
  if (std::isinf(v)) return emit_padded(out, spec, sign, "inf", 3);
  int p = spec.precision < 0 ? 6 : spec.precision;
  char buf[64];
  int n = 0;
  if (conversion == 'f' && v < 1e18) {
    if (p > 17) p = 17;
    const std::uint64_t scale = pow10_u64(p);
    std::uint64_t ip = static_cast<std::uint64_t>(v);
    std::uint64_t fp = round_half_up((v - static_cast<double>(ip)) * static_cast<double>(scale));
    if (fp >= scale) {
      ++ip;
      fp -= scale;
    }
    n = unsigned_digits(ip, 10, buf);
    n = append_fraction(buf, n, fp, p);
    return emit_padded(out, spec, sign, buf, n);
  }
  // %e (and %f of huge values): d.ddd...e+XX with p digits after the point.
  if (p > 16) p = 16;
  int e = 0;
  std::uint64_t mantissa = 0;  // p + 1 significant digits
  if (v != 0.0) {
    while (v >= 1e22) { v /= 1e22; e += 22; }
    while (v < 1e-22) { v *= 1e22; e -= 22; }
    int e10 = 0;  // floor(log10(v)) by search: |e10| <= 22 here
    while (e10 < 22 && scale_down(v, e10) >= 10.0) ++e10;
    while (e10 > -22 && scale_down(v, e10) < 1.0) --e10;
    const double m = scale_down(v, e10);  // in [1, 10)
    e += e10;
    mantissa = round_half_up(m * static_cast<double>(pow10_u64(p)));
    if (mantissa >= pow10_u64(p + 1)) {
      mantissa /= 10;
      ++e;
    }
  }
  char digits[24];
  const int nd = unsigned_digits(mantissa, 10, digits);
  for (int i = nd; i < p + 1; ++i) digits[i] = '0';  // only when v == 0
  buf[n++] = digits[0];
  if (p > 0) buf[n++] = '.';
  for (int i = 1; i <= p; ++i) buf[n++] = digits[i];
  buf[n++] = 'e';
  buf[n++] = e < 0 ? '-' : '+';
  const int ae = e < 0 ? -e : e;
  char exp_digits[24];
  const int ne = unsigned_digits(static_cast<std::uint64_t>(ae), 10, exp_digits);
  if (ne < 2) buf[n++] = '0';
  for (int i = 0; i < ne; ++i) buf[n++] = exp_digits[i];
  emit_padded(out, spec, sign, buf, n);
}

}  // namespace

int vformat(char* buf, std::uint32_t size, const char* fmt, std::va_list args) {
  Sink out(buf, size);
  while (*fmt != '\0') {
    if (*fmt != '%') {
      out.put(*fmt++);
      continue;
    }
    ++fmt;
    Spec spec;
    for (;; ++fmt) {
      if (*fmt == '-') spec.left = true;
      else if (*fmt == '0') spec.zero = true;
      else if (*fmt == '+') spec.plus = true;
      else break;
    }
    if (spec.left) spec.zero = false;
    while (*fmt >= '0' && *fmt <= '9') spec.width = spec.width * 10 + (*fmt++ - '0');
    if (*fmt == '.') {
      ++fmt;
      spec.precision = 0;
      while (*fmt >= '0' && *fmt <= '9') spec.precision = spec.precision * 10 + (*fmt++ - '0');
    }
    int longs = 0;  // 0: int, 1: long, 2: long long, 3: size_t
    while (*fmt == 'h') ++fmt;
    if (*fmt == 'z') {
      longs = 3;
      ++fmt;
    }
    while (*fmt == 'l') {
      ++longs;
      ++fmt;
    }
    const char c = *fmt;
    if (c == '\0') break;
    ++fmt;
    switch (c) {
      case '%': out.put('%'); break;
      case 'c': {
        const char ch[1] = {static_cast<char>(va_arg(args, int))};
        emit_padded(out, spec, "", ch, 1);
        break;
      }
      case 's': {
        const char* s = va_arg(args, const char*);
        if (s == nullptr) s = "(null)";
        int n = 0;
        while (s[n] != '\0' && (spec.precision < 0 || n < spec.precision)) ++n;
        spec.zero = false;
        emit_padded(out, spec, "", s, n);
        break;
      }
      case 'd':
      case 'i': {
        long long v = 0;
        if (longs == 0) v = va_arg(args, int);
        else if (longs == 1) v = va_arg(args, long);
        else if (longs == 2) v = va_arg(args, long long);
        else v = static_cast<long long>(va_arg(args, std::size_t));
        // |v| in unsigned arithmetic: well defined for the most negative value too.
        std::uint64_t magnitude = static_cast<std::uint64_t>(v);
        if (v < 0) magnitude = std::uint64_t{0} - magnitude;
        emit_integer(out, spec, v < 0, magnitude, 10);
        break;
      }
      case 'u':
      case 'x': {
        spec.plus = false;
        std::uint64_t v = 0;
        if (longs == 0) v = va_arg(args, unsigned);
        else if (longs == 1) v = va_arg(args, unsigned long);
        else if (longs == 2) v = va_arg(args, unsigned long long);
        else v = va_arg(args, std::size_t);
        emit_integer(out, spec, false, v, c == 'x' ? 16u : 10u);
        break;
      }
      case 'f':
      case 'e': emit_double(out, spec, va_arg(args, double), c); break;
      default:  // unsupported conversion: print it verbatim
        out.put('%');
        out.put(c);
        break;
    }
  }
  return out.finish();
}

int format(char* buf, std::uint32_t size, const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  const int n = vformat(buf, size, fmt, args);
  va_end(args);
  return n;
}

void print(const char* fmt, ...) {
  char line[256];  // longer output is cut: print line by line
  std::va_list args;
  va_start(args, fmt);
  vformat(line, sizeof line, fmt, args);
  va_end(args);
  write(line);
}

}  // namespace sidestep::port
