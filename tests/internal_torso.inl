// Torso and limb internals: the small dense solver, the lumbar hollow on coarse section points, slice measures.

namespace skelfit_itest {

using namespace skelfit;

TEST_CASE("torso: solve3 solves well-posed 3x3 systems and refuses singular ones") {
	Rng rng(11);
	for (int trial = 0; trial < 200; ++trial) {
		double a[3][3], x[3], m[3][4], got[3];
		for (int r = 0; r < 3; ++r) {
			x[r] = rng.uniform(-5, 5);
			for (int c = 0; c < 3; ++c) a[r][c] = rng.uniform(-1, 1) + (r == c ? 2.0 : 0.0);
		}
		for (int r = 0; r < 3; ++r) {
			m[r][3] = 0;
			for (int c = 0; c < 3; ++c) {
				m[r][c] = a[r][c];
				m[r][3] += a[r][c] * x[c];
			}
		}
		REQUIRE(solve3(m, got));
		for (int r = 0; r < 3; ++r) CHECK(fabs(got[r] - x[r]) < 1e-9);
	}
	// Rows 0 and 2 equal: singular.
	double m[3][4] = {{1, 2, 3, 1}, {0, 1, 4, 2}, {1, 2, 3, 5}}, got[3];
	CHECK_FALSE(solve3(m, got));
	double zero[3][4] = {};
	CHECK_FALSE(solve3(zero, got));
}

TEST_CASE("head: fit_sphere recovers a sphere from a cap of its points and refuses planar points") {
	Rng rng(5);
	Arena arena(nullptr);
	const Vec3 c(0.3, 1.62, -0.05);
	const double r = 0.093;
	Buf<Vec3> cap(arena);
	// The top third of the sphere (a crown's rim and above), with noise of 0.1 mm.
	for (int i = 0; i < 400; ++i) {
		double z = rng.uniform(0.3, 1), phi = rng.uniform(0, 2 * kPi), s = sqrt(1 - z * z);
		Vec3 n(s * cos(phi), z, s * sin(phi));
		cap.push_back(c + n * (r + rng.uniform(-1e-4, 1e-4)));
	}
	Vec3 got;
	double radius = 0;
	REQUIRE(fit_sphere(cap.data, cap.size(), got, radius));
	CHECK(distance(got, c) < 0.002);
	CHECK(fabs(radius - r) < 0.002);
	CHECK(fabs(got.y + radius - (c.y + r)) < 0.0005); // the vertex
	Buf<Vec3> flat(arena);
	for (int i = 0; i < 50; ++i) flat.push_back(Vec3(rng.uniform(-1, 1), 0.5, rng.uniform(-1, 1)));
	CHECK_FALSE(fit_sphere(flat.data, flat.size(), got, radius));
	CHECK_FALSE(fit_sphere(cap.data, 3, got, radius));
}

// A back whose lumbar hollow is a skewed bump d(h) = base + D x^2 (1 - x)^3 / max, x = (h - ha) / (hb - ha), deepest
// at x = 0.4; seen through a coarse mesh: section points every `spacing` (vertices on the surface), the envelope
// between them straight (the facets), as torso_silhouette builds it.
static double hollow_estimate(Arena& arena, double spacing, double phase, double H) {
	const double ha = 0.50 * H, hb = 0.80 * H, D = 0.014 * H, base = -0.04 * H;
	auto bump = [&](double h) {
		double x = std::min(std::max((h - ha) / (hb - ha), 0.0), 1.0);
		return base + D * x * x * (1 - x) * (1 - x) * (1 - x) / (0.16 * 0.216);
	};
	Silhouette s(arena);
	s.dh = 0.002 * H;
	s.h0 = 0.40 * H;
	s.count = int(0.5 * H / s.dh) + 1;
	REQUIRE(s.back.resize(size_t(s.count)));
	REQUIRE(s.front.resize(size_t(s.count)));
	std::vector<Vec2> pts;
	for (double h = s.h0 + phase * spacing; h < s.h0 + s.count * s.dh; h += spacing) pts.push_back(Vec2(bump(h), h));
	for (Vec2 p : pts) REQUIRE(s.back_points.push_back(p));
	for (int k = 0; k < s.count; ++k) {
		double h = s.h0 + k * s.dh;
		size_t i = 0;
		while (i + 2 < pts.size() && pts[i + 1].y < h) ++i;
		double t = std::min(std::max((h - pts[i].y) / (pts[i + 1].y - pts[i].y), 0.0), 1.0);
		s.back[size_t(k)] = pts[i].x + t * (pts[i + 1].x - pts[i].x);
		s.front[size_t(k)] = 0.1 * H;
	}
	double h = 0, d = 0;
	REQUIRE(hollow(s, ha, hb, h, d));
	return h - (ha + 0.4 * (hb - ha));
}

TEST_CASE("torso: the lumbar hollow is found between coarse section points, whatever their phase") {
	Arena arena(nullptr);
	const double H = 1.75;
	// Points 1 cm apart (a fine mesh) and 5..9 cm apart (a 3k proxy's back): the deepest point within a tenth of
	// the spacing (at least 2 mm) of the true one in every phase. The deepest section point alone is off by up to
	// half the spacing (45 mm), and so was the hollow's estimate before (14 mm on male1591, a 3k proxy).
	for (double spacing : {0.01, 0.05, 0.07, 0.09}) {
		for (double phase = 0; phase < 1; phase += 0.125) {
			CAPTURE(spacing);
			CAPTURE(phase);
			CHECK(fabs(hollow_estimate(arena, spacing, phase, H)) < std::max(0.002, 0.1 * spacing));
		}
	}
	// Scale invariant: the same body at 1/1000 of the size.
	CHECK(fabs(hollow_estimate(arena, 0.07e-3, 0.375, H * 1e-3)) < 0.007e-3);
}

} // namespace skelfit_itest

namespace skelfit_itest {

using namespace skelfit;

TEST_CASE("limbs: a slice's width is its larger extent and its thickness the smaller, whatever the axes' order") {
	Loop l;
	l.centroid = Vec3(1, 2, 3);
	l.perimeter = 0.2;
	l.axis[0] = Vec3(1, 0, 0);
	l.axis[1] = Vec3(0, 1, 0);
	l.axis[2] = Vec3(0, 0, 1);
	// A nearly round section whose second-moment order disagrees with its extents (a coarse wrist).
	l.diameter[0] = 0.050;
	l.diameter[1] = 0.053;
	LimbSlice s = slice_of(l);
	CHECK(s.diameter[0] == doctest::Approx(0.053));
	CHECK(s.diameter[1] == doctest::Approx(0.050));
	CHECK(s.axis[0].y == doctest::Approx(1.0));
	CHECK(s.axis[1].x == doctest::Approx(1.0));
	// Already in order: unchanged.
	l.diameter[0] = 0.07;
	l.diameter[1] = 0.04;
	s = slice_of(l);
	CHECK(s.diameter[0] == doctest::Approx(0.07));
	CHECK(s.axis[0].x == doctest::Approx(1.0));
	CHECK(s.perimeter == doctest::Approx(0.2));
	CHECK(distance(s.centroid, Vec3(1, 2, 3)) == doctest::Approx(0.0));
}

} // namespace skelfit_itest

namespace skelfit_itest {

using namespace skelfit;

// The left arm's slices of a generated MakeHuman body (heavy, short; its palm as thick as its wrist), from
// the 0.9 of the forearm on: centroid, perimeter, width, thickness. Its wrist lies at slice 11.
static void heavy_forearm(Arena& arena, Limb& limb) {
	static const double rows[][6] = {
	    {0.1752, 0.3371, 0.0173, 0.4867, 0.1547, 0.1395}, {0.1939, 0.3296, 0.0150, 0.3752, 0.1188, 0.1077},
	    {0.2212, 0.3072, 0.0134, 0.3232, 0.1089, 0.0915}, {0.2479, 0.2797, 0.0174, 0.3059, 0.1025, 0.0873},
	    {0.2745, 0.2535, 0.0228, 0.2935, 0.0985, 0.0863}, {0.2978, 0.2327, 0.0312, 0.2711, 0.0937, 0.0816},
	    {0.3204, 0.2125, 0.0538, 0.2623, 0.0883, 0.0774}, {0.3401, 0.1947, 0.0774, 0.2589, 0.0845, 0.0795},
	    {0.3609, 0.1738, 0.1002, 0.2431, 0.0782, 0.0748}, {0.3804, 0.1555, 0.1248, 0.2197, 0.0715, 0.0675},
	    {0.3974, 0.1396, 0.1487, 0.1972, 0.0633, 0.0613}, {0.4120, 0.1248, 0.1708, 0.1742, 0.0582, 0.0506},
	    {0.4203, 0.1128, 0.1887, 0.1808, 0.0622, 0.0466}, {0.4260, 0.1009, 0.2055, 0.2281, 0.0721, 0.0466},
	    {0.4313, 0.0879, 0.2334, 0.2919, 0.0904, 0.0466}, {0.4425, 0.0678, 0.2884, 0.0603, 0.0202, 0.0184},
	    {0.4423, 0.0615, 0.2954, 0.0522, 0.0167, 0.0163}, {0.4426, 0.0555, 0.3029, 0.0475, 0.0155, 0.0149},
	    {0.4423, 0.0481, 0.3104, 0.0418, 0.0139, 0.0112}};
	limb.count = int(sizeof(rows) / sizeof(rows[0]));
	std::vector<Vec3> pts, mea;
	for (int i = 0; i < limb.count; ++i) {
		const double* r = rows[i];
		limb.s[i].centroid = Vec3(r[0], r[1], r[2]);
		limb.s[i].perimeter = r[3];
		limb.s[i].diameter[0] = r[4];
		limb.s[i].diameter[1] = r[5];
		pts.push_back(limb.s[i].centroid);
		mea.push_back(Vec3(r[3], r[4], r[5]));
	}
	REQUIRE(bspline_interpolate(arena, pts.data(), pts.size(), false, limb.centroid));
	REQUIRE(bspline_interpolate(arena, mea.data(), mea.size(), false, limb.measures));
}

TEST_CASE("limbs: a wrist is not taken in the spline's dip between slices of equal thickness before the fingers") {
	Arena arena(nullptr);
	Limb* limb = new Limb();
	heavy_forearm(arena, *limb);
	Vec3 wrist;
	REQUIRE(fit_wrist(arena, *limb, 5.0, wrist));
	// MakeHuman's wrist joint of that body: (0.4177, 0.1222, 0.1770); slice 11 is 7 mm from it. The ringing
	// spline's dip lay 1.8 slices into the hand, 27 mm off.
	CHECK(distance(wrist, Vec3(0.4177, 0.1222, 0.1770)) < 0.012);
	delete limb;
}

} // namespace skelfit_itest
