// World files v1: see world.hpp and CONTRACTS.md section 4.
#include "world.hpp"

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiansPerDegree = kPi / 180.0;
constexpr double kDefaultTapeWidth_m = 0.05;  // CONTRACTS 4: "(width 0.05)"
// A PGM sample is dark (an obstacle) below half of full scale: "dark (<128)"
// on the usual 8-bit scale, applied as value/maxval < 128/255 for other maxvals.
constexpr unsigned kDarkBelow8bit = 128;
constexpr unsigned kFullScale8bit = 255;
// Guards against a corrupt header asking for gigabytes: 16k x 16k pixels is
// far beyond any room map (a 50 m room at 5 cm is 1000 pixels).
constexpr long kMaxPgmSide_px = 16384;
// A line holds at most this many words; more is certainly a mistake and
// keeps a pathological line from growing the token list without bound.
constexpr size_t kMaxTokens = 64;

bool parse_double(const std::string& token, double* value) {
    if (token.empty()) {
        return false;
    }
    const char* begin = token.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end != begin + token.size() || errno == ERANGE || !std::isfinite(v)) {
        return false;
    }
    // strtod also takes hexadecimal ("0x1p3"); a world file is written by
    // people in decimal, and "0x10" is more likely a typo than a number.
    if (std::strchr(begin, 'x') != nullptr || std::strchr(begin, 'X') != nullptr) {
        return false;
    }
    *value = v;
    return true;
}

bool is_number(const std::string& token) {
    double ignored = 0.0;
    return parse_double(token, &ignored);
}

struct LineItem {
    int line = 0;
    bool seen = false;
};

class Parser {
   public:
    Parser(const char* file_name, const char* base_dir, World* out, WorldError* error)
        : m_file(file_name != nullptr ? file_name : "(world)"),
          m_base_dir(base_dir != nullptr ? base_dir : ""),
          m_out(out),
          m_error(error) {}

    bool run(const char* text, size_t length);

   private:
    bool fail(int line, const char* format, ...) __attribute__((format(printf, 3, 4)));
    bool parse_line(int line, const std::vector<std::string>& tokens);
    //! Reads between min and max numbers from tokens[first..]; the rest must be
    //! attributes when `attributes` is non-null, else nothing.
    //! `mover`, when non-null, also takes the mover's own attributes (speed,
    //! mode, delay) and must be given its speed.
    bool numbers_and_attributes(int line, const std::vector<std::string>& tokens, size_t first, size_t min_count,
                                size_t max_count, const char* usage, double* numbers, size_t* count,
                                Attributes* attributes, Mover* mover = nullptr);
    bool parse_attribute(int line, const std::string& token, Attributes* attributes, unsigned* seen_mask,
                         Mover* mover);
    bool parse_mover(int line, const std::vector<std::string>& tokens);
    bool load_grid(int line, const std::string& file, double resolution_m, double ox_m, double oy_m,
                   const Attributes& attributes);

    std::string m_file;
    std::string m_base_dir;
    World* m_out;
    WorldError* m_error;
    bool m_have_header = false;
    LineItem m_bounds;
    LineItem m_start;
    LineItem m_goal;
};

bool Parser::fail(int line, const char* format, ...) {
    char what[400];
    va_list args;
    va_start(args, format);
    std::vsnprintf(what, sizeof what, format, args);
    va_end(args);
    if (m_error != nullptr) {
        std::snprintf(m_error->message, sizeof m_error->message, "%s:%d: %s", m_file.c_str(), line, what);
        m_error->line = line;
    }
    return false;
}

bool Parser::parse_attribute(int line, const std::string& token, Attributes* attributes, unsigned* seen_mask,
                             Mover* mover) {
    const size_t eq = token.find('=');
    const std::string name = token.substr(0, eq);
    const std::string value = token.substr(eq + 1);
    unsigned bit = 0;
    if (name == "height") {
        bit = 1u;
        double h = 0.0;
        if (!parse_double(value, &h)) {
            return fail(line, "height=%s: not a number", value.c_str());
        }
        if (!(h > 0.0)) {
            return fail(line, "height=%s out of range (must be > 0 m)", value.c_str());
        }
        attributes->height_m = h;
    } else if (name == "base") {
        bit = 2u;
        if (value == "blue") {
            attributes->base = BaseColour::blue;
        } else if (value == "plain") {
            attributes->base = BaseColour::plain;
        } else {
            return fail(line, "base=%s: unknown value (blue or plain)", value.c_str());
        }
    } else if (name == "surface") {
        bit = 4u;
        if (value == "matte") {
            attributes->surface = Surface::matte;
        } else if (value == "smooth") {
            attributes->surface = Surface::smooth;
        } else if (value == "glass") {
            attributes->surface = Surface::glass;
        } else {
            return fail(line, "surface=%s: unknown value (matte, smooth or glass)", value.c_str());
        }
    } else if (mover != nullptr && name == "speed") {
        bit = 8u;
        double v = 0.0;
        if (!parse_double(value, &v)) {
            return fail(line, "speed=%s: not a number", value.c_str());
        }
        if (!(v > 0.0) || v > kMaxMoverSpeed_mps) {
            return fail(line, "speed=%s out of range (0 < speed <= %g m/s)", value.c_str(), kMaxMoverSpeed_mps);
        }
        mover->speed_mps = v;
    } else if (mover != nullptr && name == "mode") {
        bit = 16u;
        if (value == "bounce") {
            mover->mode = MoverMode::bounce;
        } else if (value == "loop") {
            mover->mode = MoverMode::loop;
        } else if (value == "once") {
            mover->mode = MoverMode::once;
        } else {
            return fail(line, "mode=%s: unknown value (bounce, loop or once)", value.c_str());
        }
    } else if (mover != nullptr && name == "delay") {
        bit = 32u;
        double d = 0.0;
        if (!parse_double(value, &d)) {
            return fail(line, "delay=%s: not a number", value.c_str());
        }
        if (!(d >= 0.0)) {
            return fail(line, "delay=%s out of range (must be >= 0 s)", value.c_str());
        }
        mover->delay_s = d;
    } else if (mover != nullptr) {
        return fail(line, "unknown attribute '%s' (height, base, surface, speed, mode or delay)", name.c_str());
    } else {
        return fail(line, "unknown attribute '%s' (height, base or surface)", name.c_str());
    }
    if ((*seen_mask & bit) != 0) {
        return fail(line, "attribute '%s' given twice", name.c_str());
    }
    *seen_mask |= bit;
    return true;
}

bool Parser::numbers_and_attributes(int line, const std::vector<std::string>& tokens, size_t first, size_t min_count,
                                    size_t max_count, const char* usage, double* numbers, size_t* count,
                                    Attributes* attributes, Mover* mover) {
    size_t n = 0;
    size_t i = first;
    for (; i < tokens.size(); ++i) {
        const std::string& t = tokens[i];
        if (t.find('=') != std::string::npos) {
            break;  // the attributes begin
        }
        double v = 0.0;
        if (!parse_double(t, &v)) {
            if (n < max_count) {
                return fail(line, "bad number '%s' (usage: %s)", t.c_str(), usage);
            }
            return fail(line, "unexpected '%s' after the numbers (usage: %s)", t.c_str(), usage);
        }
        if (n == max_count) {
            return fail(line, "extra number '%s' (usage: %s)", t.c_str(), usage);
        }
        numbers[n++] = v;
    }
    if (n < min_count) {
        return fail(line, "missing number: %zu given, %zu needed (usage: %s)", n, min_count, usage);
    }
    unsigned seen = 0;
    for (; i < tokens.size(); ++i) {
        const std::string& t = tokens[i];
        if (attributes == nullptr) {
            return fail(line, "unexpected '%s' (usage: %s)", t.c_str(), usage);
        }
        if (t.find('=') == std::string::npos) {
            if (is_number(t)) {
                return fail(line, "number '%s' after the attributes (usage: %s)", t.c_str(), usage);
            }
            return fail(line, "unexpected '%s' (attributes are NAME=VALUE; usage: %s)", t.c_str(), usage);
        }
        if (!parse_attribute(line, t, attributes, &seen, mover)) {
            return false;
        }
    }
    if (mover != nullptr && (seen & 8u) == 0) {
        return fail(line, "missing speed=V (usage: %s)", usage);
    }
    *count = n;
    return true;
}

bool Parser::parse_line(int line, const std::vector<std::string>& tokens) {
    const std::string& keyword = tokens[0];
    if (!m_have_header) {
        if (keyword != "world") {
            return fail(line, "missing header: the first line must be 'world v1', not '%s'", keyword.c_str());
        }
        if (tokens.size() != 2) {
            return fail(line, "the header is 'world v1'");
        }
        if (tokens[1] != "v1") {
            return fail(line, "unsupported world format '%s' (this reader knows v1)", tokens[1].c_str());
        }
        m_have_header = true;
        return true;
    }
    double v[8] = {};
    size_t n = 0;
    if (keyword == "world") {
        return fail(line, "duplicate header 'world'");
    }
    if (keyword == "bounds") {
        constexpr const char* kUsage = "bounds XMIN YMIN XMAX YMAX";
        if (m_bounds.seen) {
            return fail(line, "duplicate bounds (first on line %d)", m_bounds.line);
        }
        if (!numbers_and_attributes(line, tokens, 1, 4, 4, kUsage, v, &n, nullptr)) {
            return false;
        }
        if (!(v[0] < v[2]) || !(v[1] < v[3])) {
            return fail(line, "empty bounds: need XMIN < XMAX and YMIN < YMAX");
        }
        m_out->bounds = Bounds{v[0], v[1], v[2], v[3]};
        m_bounds = LineItem{line, true};
        return true;
    }
    if (keyword == "tape") {
        constexpr const char* kUsage = "tape red|green X1 Y1 X2 Y2 [WIDTH]";
        if (tokens.size() < 2) {
            return fail(line, "missing colour (usage: %s)", kUsage);
        }
        Tape tape;
        if (tokens[1] == "red") {
            tape.colour = TapeColour::red;
        } else if (tokens[1] == "green") {
            tape.colour = TapeColour::green;
        } else {
            return fail(line, "unknown tape colour '%s' (red or green)", tokens[1].c_str());
        }
        if (!numbers_and_attributes(line, tokens, 2, 4, 5, kUsage, v, &n, nullptr)) {
            return false;
        }
        tape.x1_m = v[0];
        tape.y1_m = v[1];
        tape.x2_m = v[2];
        tape.y2_m = v[3];
        tape.width_m = n == 5 ? v[4] : kDefaultTapeWidth_m;
        if (!(tape.width_m > 0.0)) {
            return fail(line, "tape width %g out of range (must be > 0 m)", tape.width_m);
        }
        if (tape.x1_m == tape.x2_m && tape.y1_m == tape.y2_m) {
            return fail(line, "tape of zero length (its two ends are the same point)");
        }
        m_out->tapes.push_back(tape);
        return true;
    }
    if (keyword == "box") {
        constexpr const char* kUsage = "box CX CY SX SY [YAW] [ATTR...]";
        Box box;
        if (!numbers_and_attributes(line, tokens, 1, 4, 5, kUsage, v, &n, &box.attributes)) {
            return false;
        }
        if (!(v[2] > 0.0) || !(v[3] > 0.0)) {
            return fail(line, "box size %g x %g out of range (both must be > 0 m)", v[2], v[3]);
        }
        box.cx_m = v[0];
        box.cy_m = v[1];
        box.sx_m = v[2];
        box.sy_m = v[3];
        box.yaw_rad = n == 5 ? v[4] * kRadiansPerDegree : 0.0;
        m_out->boxes.push_back(box);
        return true;
    }
    if (keyword == "circle") {
        constexpr const char* kUsage = "circle CX CY R [ATTR...]";
        Circle circle;
        if (!numbers_and_attributes(line, tokens, 1, 3, 3, kUsage, v, &n, &circle.attributes)) {
            return false;
        }
        if (!(v[2] > 0.0)) {
            return fail(line, "circle radius %g out of range (must be > 0 m)", v[2]);
        }
        circle.cx_m = v[0];
        circle.cy_m = v[1];
        circle.radius_m = v[2];
        m_out->circles.push_back(circle);
        return true;
    }
    if (keyword == "grid") {
        constexpr const char* kUsage = "grid FILE.pgm RESOLUTION OX OY [ATTR...]";
        if (tokens.size() < 2 || tokens[1].find('=') != std::string::npos) {
            return fail(line, "missing image file (usage: %s)", kUsage);
        }
        Attributes attributes;
        if (!numbers_and_attributes(line, tokens, 2, 3, 3, kUsage, v, &n, &attributes)) {
            return false;
        }
        if (!(v[0] > 0.0)) {
            return fail(line, "grid resolution %g out of range (must be > 0 m per pixel)", v[0]);
        }
        return load_grid(line, tokens[1], v[0], v[1], v[2], attributes);
    }
    if (keyword == "mover") {
        return parse_mover(line, tokens);
    }
    if (keyword == "start") {
        constexpr const char* kUsage = "start X Y THETA";
        if (m_start.seen) {
            return fail(line, "duplicate start (first on line %d)", m_start.line);
        }
        if (!numbers_and_attributes(line, tokens, 1, 3, 3, kUsage, v, &n, nullptr)) {
            return false;
        }
        m_out->start = WorldPose{v[0], v[1], v[2] * kRadiansPerDegree};
        m_start = LineItem{line, true};
        return true;
    }
    if (keyword == "goal") {
        constexpr const char* kUsage = "goal X Y";
        if (m_goal.seen) {
            return fail(line, "duplicate goal (first on line %d)", m_goal.line);
        }
        if (!numbers_and_attributes(line, tokens, 1, 2, 2, kUsage, v, &n, nullptr)) {
            return false;
        }
        m_out->has_goal = true;
        m_out->goal_x_m = v[0];
        m_out->goal_y_m = v[1];
        m_goal = LineItem{line, true};
        return true;
    }
    return fail(line, "unknown keyword '%s' (world, bounds, tape, box, circle, grid, mover, start, goal)", keyword.c_str());
}

bool Parser::parse_mover(int line, const std::vector<std::string>& tokens) {
    constexpr const char* kCircleUsage = "mover circle R path X1 Y1 X2 Y2 [X Y ...] speed=V [mode=bounce|loop|once] "
                                         "[delay=S] [ATTR...]";
    constexpr const char* kBoxUsage = "mover box SX SY [YAW] path X1 Y1 X2 Y2 [X Y ...] speed=V "
                                      "[mode=bounce|loop|once] [delay=S] [ATTR...]";
    if (tokens.size() < 2) {
        return fail(line, "missing shape: circle or box (usage: %s)", kCircleUsage);
    }
    Mover mover;
    mover.line = line;
    const char* usage = kCircleUsage;
    if (tokens[1] == "circle") {
        mover.shape = MoverShape::circle;
    } else if (tokens[1] == "box") {
        mover.shape = MoverShape::box;
        usage = kBoxUsage;
    } else {
        return fail(line, "unknown mover shape '%s' (circle or box)", tokens[1].c_str());
    }
    size_t path_at = 2;
    while (path_at < tokens.size() && tokens[path_at] != "path") {
        ++path_at;
    }
    if (path_at == tokens.size()) {
        return fail(line, "missing 'path' (usage: %s)", usage);
    }
    // The shape's numbers: between the shape word and 'path'.
    const std::vector<std::string> head(tokens.begin(), tokens.begin() + static_cast<long>(path_at));
    double v[3] = {};
    size_t n = 0;
    if (mover.shape == MoverShape::circle) {
        if (!numbers_and_attributes(line, head, 2, 1, 1, usage, v, &n, nullptr)) {
            return false;
        }
        if (!(v[0] > 0.0)) {
            return fail(line, "mover radius %g out of range (must be > 0 m)", v[0]);
        }
        mover.radius_m = v[0];
    } else {
        if (!numbers_and_attributes(line, head, 2, 2, 3, usage, v, &n, nullptr)) {
            return false;
        }
        if (!(v[0] > 0.0) || !(v[1] > 0.0)) {
            return fail(line, "mover box size %g x %g out of range (both must be > 0 m)", v[0], v[1]);
        }
        mover.sx_m = v[0];
        mover.sy_m = v[1];
        mover.yaw_rad = n == 3 ? v[2] * kRadiansPerDegree : 0.0;
    }
    // The waypoints, then the attributes.
    double points[kMaxTokens] = {};
    if (!numbers_and_attributes(line, tokens, path_at + 1, 4, kMaxTokens, usage, points, &n, &mover.attributes,
                                &mover)) {
        return false;  // fewer than two waypoints is "missing number"
    }
    if (n % 2 != 0) {
        return fail(line, "path: %zu numbers, not X Y pairs (usage: %s)", n, usage);
    }
    for (size_t k = 0; k < n; k += 2) {
        mover.path.push_back(Waypoint{points[k], points[k + 1]});
    }
    const size_t count = mover.path.size();
    for (size_t k = 0; k + 1 < count; ++k) {
        if (mover.path[k].x_m == mover.path[k + 1].x_m && mover.path[k].y_m == mover.path[k + 1].y_m) {
            return fail(line, "path: waypoints %zu and %zu are the same point", k + 1, k + 2);
        }
    }
    if (mover.mode == MoverMode::loop && count > 2 && mover.path[0].x_m == mover.path[count - 1].x_m &&
        mover.path[0].y_m == mover.path[count - 1].y_m) {
        return fail(line, "path: the last waypoint repeats the first (a loop closes itself)");
    }
    m_out->movers.push_back(mover);
    return true;
}

// ---- PGM (netpbm P2 and P5) ------------------------------------------------------

struct PgmImage {
    long width = 0;
    long height = 0;
    unsigned maxval = 0;
    std::vector<uint16_t> samples;  // row-major, top row first
};

// Reads one header integer, skipping whitespace and '#' comments.
bool pgm_header_int(const std::string& data, size_t* pos, long* value) {
    size_t p = *pos;
    for (;;) {
        while (p < data.size() && (data[p] == ' ' || data[p] == '\t' || data[p] == '\n' || data[p] == '\r' ||
                                   data[p] == '\v' || data[p] == '\f')) {
            ++p;
        }
        if (p < data.size() && data[p] == '#') {
            while (p < data.size() && data[p] != '\n') {
                ++p;
            }
            continue;
        }
        break;
    }
    if (p >= data.size() || data[p] < '0' || data[p] > '9') {
        return false;
    }
    long v = 0;
    while (p < data.size() && data[p] >= '0' && data[p] <= '9') {
        v = v * 10 + (data[p] - '0');
        if (v > 1000000000L) {
            return false;
        }
        ++p;
    }
    *value = v;
    *pos = p;
    return true;
}

// Returns nullptr on success, else what is wrong.
const char* parse_pgm(const std::string& data, PgmImage* image) {
    if (data.size() < 2 || data[0] != 'P' || (data[1] != '2' && data[1] != '5')) {
        return "not a PGM image (P2 or P5)";
    }
    const bool binary = data[1] == '5';
    size_t pos = 2;
    long maxval = 0;
    if (!pgm_header_int(data, &pos, &image->width) || !pgm_header_int(data, &pos, &image->height) ||
        !pgm_header_int(data, &pos, &maxval)) {
        return "bad PGM header (width, height, maxval)";
    }
    if (image->width < 1 || image->height < 1 || image->width > kMaxPgmSide_px || image->height > kMaxPgmSide_px) {
        return "PGM size out of range";
    }
    if (maxval < 1 || maxval > 65535) {
        return "PGM maxval out of range (1..65535)";
    }
    image->maxval = static_cast<unsigned>(maxval);
    const size_t count = static_cast<size_t>(image->width) * static_cast<size_t>(image->height);
    image->samples.assign(count, 0);
    if (binary) {
        ++pos;  // exactly one whitespace byte separates the header from the raster
        const size_t bytes_per_sample = maxval < 256 ? 1 : 2;
        if (data.size() < pos + count * bytes_per_sample) {
            return "PGM raster is shorter than width x height";
        }
        for (size_t i = 0; i < count; ++i) {
            const size_t at = pos + i * bytes_per_sample;
            unsigned v = static_cast<uint8_t>(data[at]);
            if (bytes_per_sample == 2) {
                v = (v << 8) | static_cast<uint8_t>(data[at + 1]);  // 16-bit samples are big-endian
            }
            image->samples[i] = static_cast<uint16_t>(v);
        }
    } else {
        for (size_t i = 0; i < count; ++i) {
            long v = 0;
            if (!pgm_header_int(data, &pos, &v)) {
                return "PGM raster is shorter than width x height";
            }
            if (v > maxval) {
                return "PGM sample above maxval";
            }
            image->samples[i] = static_cast<uint16_t>(v);
        }
    }
    return nullptr;
}

bool read_whole_file(const std::string& path, std::string* data) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        return false;
    }
    char chunk[4096];
    size_t got = 0;
    while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0) {
        data->append(chunk, got);
    }
    const bool ok = std::ferror(f) == 0;
    std::fclose(f);
    return ok;
}

bool Parser::load_grid(int line, const std::string& file, double resolution_m, double ox_m, double oy_m,
                       const Attributes& attributes) {
    std::string path = file;
    if (!file.empty() && file[0] != '/' && !m_base_dir.empty()) {
        path = m_base_dir + "/" + file;
    }
    std::string data;
    if (!read_whole_file(path, &data)) {
        return fail(line, "grid %s: cannot read %s: %s", file.c_str(), path.c_str(), std::strerror(errno));
    }
    PgmImage image;
    if (const char* what = parse_pgm(data, &image)) {
        return fail(line, "grid %s: %s", file.c_str(), what);
    }
    const size_t width = static_cast<size_t>(image.width);
    const size_t height = static_cast<size_t>(image.height);
    auto dark = [&](size_t row, size_t col) {
        return static_cast<unsigned>(image.samples[row * width + col]) * kFullScale8bit <
               kDarkBelow8bit * image.maxval;
    };
    // Merge runs of dark pixels: horizontal runs per row, and a run that
    // repeats exactly on the next row extends the same rectangle downwards.
    struct Open {
        size_t col0, col1, row0;  // columns [col0, col1), rows [row0, current)
        bool matched;
    };
    std::vector<Open> open;
    std::vector<Open> next;
    auto emit = [&](const Open& r, size_t row_end) {
        Box box;
        const double x0 = ox_m + static_cast<double>(r.col0) * resolution_m;
        const double x1 = ox_m + static_cast<double>(r.col1) * resolution_m;
        // Row 0 is the top of the image; (OX, OY) is the bottom-left corner of
        // the bottom-left pixel (ROS map_server's origin).
        const double y0 = oy_m + static_cast<double>(height - row_end) * resolution_m;
        const double y1 = oy_m + static_cast<double>(height - r.row0) * resolution_m;
        box.cx_m = 0.5 * (x0 + x1);
        box.cy_m = 0.5 * (y0 + y1);
        box.sx_m = x1 - x0;
        box.sy_m = y1 - y0;
        box.attributes = attributes;
        m_out->boxes.push_back(box);
    };
    for (size_t row = 0; row <= height; ++row) {
        next.clear();
        for (Open& r : open) {
            r.matched = false;
        }
        size_t col = 0;
        while (row < height && col < width) {
            if (!dark(row, col)) {
                ++col;
                continue;
            }
            const size_t start = col;
            while (col < width && dark(row, col)) {
                ++col;
            }
            bool extended = false;
            for (Open& r : open) {
                if (!r.matched && r.col0 == start && r.col1 == col) {
                    r.matched = true;
                    next.push_back(r);
                    extended = true;
                    break;
                }
            }
            if (!extended) {
                next.push_back(Open{start, col, row, true});
            }
        }
        for (const Open& r : open) {
            if (!r.matched) {
                emit(r, row);
            }
        }
        open.swap(next);
    }
    return true;
}

bool Parser::run(const char* text, size_t length) {
    *m_out = World();
    int line = 0;
    size_t pos = 0;
    std::vector<std::string> tokens;
    while (pos < length) {
        ++line;
        size_t end = pos;
        while (end < length && text[end] != '\n') {
            ++end;
        }
        std::string content(text + pos, end - pos);
        pos = end + 1;
        const size_t hash = content.find('#');
        if (hash != std::string::npos) {
            content.resize(hash);
        }
        tokens.clear();
        size_t i = 0;
        while (i < content.size()) {
            while (i < content.size() && (content[i] == ' ' || content[i] == '\t' || content[i] == '\r')) {
                ++i;
            }
            const size_t t0 = i;
            while (i < content.size() && content[i] != ' ' && content[i] != '\t' && content[i] != '\r') {
                ++i;
            }
            if (i > t0) {
                if (tokens.size() == kMaxTokens) {
                    return fail(line, "line too long (more than %zu words)", kMaxTokens);
                }
                tokens.emplace_back(content, t0, i - t0);
            }
        }
        if (tokens.empty()) {
            continue;
        }
        if (!parse_line(line, tokens)) {
            return false;
        }
    }
    const int last_line = line > 0 ? line : 1;
    if (!m_have_header) {
        return fail(last_line, "missing header 'world v1' (the file has no items)");
    }
    if (!m_bounds.seen) {
        return fail(last_line, "missing bounds (bounds XMIN YMIN XMAX YMAX)");
    }
    if (!m_start.seen) {
        return fail(last_line, "missing start (start X Y THETA)");
    }
    const Bounds& b = m_out->bounds;
    const WorldPose& s = m_out->start;
    if (s.x_m <= b.xmin_m || s.x_m >= b.xmax_m || s.y_m <= b.ymin_m || s.y_m >= b.ymax_m) {
        return fail(m_start.line, "start (%g, %g) is outside the bounds", s.x_m, s.y_m);
    }
    if (m_out->has_goal && (m_out->goal_x_m <= b.xmin_m || m_out->goal_x_m >= b.xmax_m ||
                            m_out->goal_y_m <= b.ymin_m || m_out->goal_y_m >= b.ymax_m)) {
        return fail(m_goal.line, "goal (%g, %g) is outside the bounds", m_out->goal_x_m, m_out->goal_y_m);
    }
    for (const Mover& mover : m_out->movers) {
        for (const Waypoint& p : mover.path) {
            if (p.x_m <= b.xmin_m || p.x_m >= b.xmax_m || p.y_m <= b.ymin_m || p.y_m >= b.ymax_m) {
                return fail(mover.line, "mover waypoint (%g, %g) is outside the bounds", p.x_m, p.y_m);
            }
        }
    }
    return true;
}

}  // namespace

bool parse_world_text(const char* file_name, const char* text, size_t length, const char* base_dir, World* out,
                      WorldError* error) {
    if (error != nullptr) {
        error->message[0] = '\0';
        error->line = 0;
    }
    Parser parser(file_name, base_dir, out, error);
    return parser.run(text != nullptr ? text : "", text != nullptr ? length : 0);
}

bool load_world_file(const char* path, World* out, WorldError* error) {
    std::string data;
    if (!read_whole_file(path, &data)) {
        if (error != nullptr) {
            std::snprintf(error->message, sizeof error->message, "%s: cannot read: %s", path, std::strerror(errno));
            error->line = 0;
        }
        return false;
    }
    std::string dir(path);
    const size_t slash = dir.rfind('/');
    dir = slash == std::string::npos ? std::string(".") : dir.substr(0, slash == 0 ? 1 : slash);
    return parse_world_text(path, data.c_str(), data.size(), dir.c_str(), out, error);
}

}  // namespace sim
