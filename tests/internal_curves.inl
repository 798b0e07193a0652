// Curves: interpolating cubic B-splines, Catmull-Rom splines, least-squares line and circle fits.

namespace skelfit_itest {

using namespace skelfit;

inline std::vector<Vec3> random_points(Rng& rng, size_t n, double spread) {
	std::vector<Vec3> p;
	for (size_t i = 0; i < n; ++i)
		p.push_back(Vec3(rng.uniform(-spread, spread), rng.uniform(-spread, spread), rng.uniform(-spread, spread)));
	return p;
}

TEST_CASE("curves: open and closed B-splines pass through their data points at integer parameters") {
	Rng rng(21);
	Arena arena(nullptr);
	double worst_open = 0, worst_closed = 0;
	for (size_t n = 1; n <= 30; ++n) {
		std::vector<Vec3> p = random_points(rng, n, 2);
		BSpline open, closed;
		REQUIRE(bspline_interpolate(arena, p.data(), n, false, open));
		REQUIRE(bspline_interpolate(arena, p.data(), n, true, closed));
		CHECK_FALSE(open.closed);
		CHECK(closed.closed == (n >= 3));
		CHECK(open.max_parameter() == double(n) - 1);
		for (size_t i = 0; i < n; ++i) {
			worst_open = std::max(worst_open, distance(open.evaluate(double(i)), p[i]));
			worst_closed = std::max(worst_closed, distance(closed.evaluate(double(i)), p[i]));
		}
		if (n >= 3) {
			CHECK(closed.max_parameter() == double(n));
			// Periodic: u = n is the first point again, and u + n equals u.
			CHECK(distance(closed.evaluate(double(n)), p[0]) < 1e-12);
			CHECK(distance(closed.evaluate(0.37), closed.evaluate(0.37 + double(n))) < 1e-12);
			CHECK(distance(closed.evaluate(-0.25), closed.evaluate(double(n) - 0.25)) < 1e-12);
		}
	}
	CHECK(worst_open < 1e-12);
	CHECK(worst_closed < 1e-12);
	CHECK_FALSE(arena.failed);
	BSpline empty;
	CHECK_FALSE(bspline_interpolate(arena, nullptr, 0, false, empty));
	CHECK(length(empty.evaluate(0.5)) == 0);
}

TEST_CASE("curves: B-spline derivatives match finite differences; open ends have zero second derivative") {
	Rng rng(22);
	Arena arena(nullptr);
	std::vector<Vec3> p = random_points(rng, 12, 1);
	for (int closed = 0; closed < 2; ++closed) {
		BSpline s;
		REQUIRE(bspline_interpolate(arena, p.data(), p.size(), closed != 0, s));
		double worst1 = 0, worst2 = 0;
		const double h = 1e-5;
		for (int k = 0; k < 30; ++k) {
			// Inside segments (the third derivative jumps at integer u), within the open curve's [0, 11].
			double u = (k / 3) + 0.25 * (1 + k % 3);
			Vec3 fd1 = (s.evaluate(u + h) - s.evaluate(u - h)) * (1 / (2 * h));
			Vec3 fd2 = (s.evaluate(u + h, 1) - s.evaluate(u - h, 1)) * (1 / (2 * h));
			worst1 = std::max(worst1, distance(fd1, s.evaluate(u, 1)));
			worst2 = std::max(worst2, distance(fd2, s.evaluate(u, 2)));
		}
		// Central differences with h = 1e-5 on values ~1: truncation ~h^2, rounding ~1e-16 / h.
		CHECK(worst1 < 1e-8);
		CHECK(worst2 < 1e-8);
	}
	// Natural end conditions: C(-1) = 2 C(0) - C(1) makes the second derivative vanish at both ends.
	BSpline open;
	REQUIRE(bspline_interpolate(arena, p.data(), p.size(), false, open));
	CHECK(length(open.evaluate(0, 2)) < 1e-12);
	CHECK(length(open.evaluate(open.max_parameter(), 2)) < 1e-12);
	// Outside [0, n-1] the open curve is clamped to its ends.
	CHECK(distance(open.evaluate(-3), p.front()) < 1e-12);
	CHECK(distance(open.evaluate(40), p.back()) < 1e-12);
}

TEST_CASE("curves: a closed B-spline through 64 points of a circle has curvature 1/r") {
	Arena arena(nullptr);
	for (double r : {0.05, 1.0, 37.0}) {
		std::vector<Vec3> p;
		Vec3 c(3, -1, 2);
		for (int i = 0; i < 64; ++i) {
			double a = 2 * kPi * i / 64;
			p.push_back(c + Vec3(r * cos(a), 0, r * sin(a)));
		}
		BSpline s;
		REQUIRE(bspline_interpolate(arena, p.data(), p.size(), true, s));
		double worst_k = 0, worst_r = 0;
		for (int k = 0; k < 640; ++k) {
			double u = k * 0.1;
			worst_k = std::max(worst_k, fabs(s.curvature(u) * r - 1));
			worst_r = std::max(worst_r, fabs(distance(s.evaluate(u), c) / r - 1));
		}
		CHECK(worst_k < 0.01);
		// Between data points the curve stays within 1e-5 r of the circle (interpolation error ~ (2 pi / 64)^4).
		CHECK(worst_r < 1e-4);
	}
}

TEST_CASE("curves: B-spline scalar channels reproduce linear data exactly") {
	Arena arena(nullptr);
	// Perimeter-like channel in x, a linear ramp; y constant; z zero.
	std::vector<Vec3> v;
	for (int i = 0; i < 9; ++i) v.push_back(Vec3(0.5 + 0.25 * i, 3, 0));
	BSpline s;
	REQUIRE(bspline_interpolate(arena, v.data(), v.size(), false, s));
	double worst = 0, worst_d = 0;
	for (int k = 0; k <= 80; ++k) {
		double u = k * 0.1;
		Vec3 e = s.evaluate(u);
		worst = std::max(worst, fabs(e.x - (0.5 + 0.25 * u)) + fabs(e.y - 3) + fabs(e.z));
		worst_d = std::max(worst_d, fabs(s.evaluate(u, 1).x - 0.25));
	}
	CHECK(worst < 1e-13);
	CHECK(worst_d < 1e-13);
	// A constant closed channel stays constant.
	std::vector<Vec3> c(5, Vec3(2, 2, 2));
	BSpline cs;
	REQUIRE(bspline_interpolate(arena, c.data(), c.size(), true, cs));
	CHECK(distance(cs.evaluate(1.7), Vec3(2, 2, 2)) < 1e-14);
	CHECK(length(cs.evaluate(3.3, 1)) < 1e-14);
	// One point: a constant; two points: the straight segment.
	BSpline one, two;
	REQUIRE(bspline_interpolate(arena, c.data(), 1, false, one));
	CHECK(distance(one.evaluate(0.4), Vec3(2, 2, 2)) == 0);
	CHECK(length(one.evaluate(0.4, 1)) == 0);
	Vec3 seg[2] = {Vec3(0, 0, 0), Vec3(2, 4, 6)};
	REQUIRE(bspline_interpolate(arena, seg, 2, true, two));
	CHECK_FALSE(two.closed);
	CHECK(distance(two.evaluate(0.25), Vec3(0.5, 1, 1.5)) < 1e-14);
}

TEST_CASE("curves: Catmull-Rom knots are uniform, centripetal or chordal cumulative distances") {
	Arena arena(nullptr);
	Vec3 p[4] = {Vec3(0, 0, 0), Vec3(3, 4, 0), Vec3(3, 4, 9), Vec3(3, 4, 9.25)};
	CatmullRom u, c, d;
	REQUIRE(catmull_rom_build(arena, p, 4, 0.0, u));
	REQUIRE(catmull_rom_build(arena, p, 4, 0.5, c));
	REQUIRE(catmull_rom_build(arena, p, 4, 1.0, d));
	double lengths[3] = {5, 9, 0.25};
	double tu = 0, tc = 0, td = 0;
	for (int i = 0; i < 4; ++i) {
		if (i > 0) {
			tu += 1;
			tc += sqrt(lengths[i - 1]);
			td += lengths[i - 1];
		}
		CHECK(u.knots[size_t(i)] == doctest::Approx(tu).epsilon(1e-15));
		CHECK(c.knots[size_t(i)] == doctest::Approx(tc).epsilon(1e-15));
		CHECK(d.knots[size_t(i)] == doctest::Approx(td).epsilon(1e-15));
	}
	CHECK(d.t_begin() == 0);
	CHECK(d.t_end() == doctest::Approx(14.25));
	CHECK(u.t_end() == 3);
}

TEST_CASE("curves: Catmull-Rom interpolates its control points at their knots (alpha 0, 0.5, 1)") {
	Rng rng(23);
	Arena arena(nullptr);
	std::vector<Vec3> p = random_points(rng, 15, 3);
	for (double alpha : {0.0, 0.5, 1.0}) {
		CatmullRom cr;
		REQUIRE(catmull_rom_build(arena, p.data(), p.size(), alpha, cr));
		double worst = 0;
		for (size_t i = 0; i < p.size(); ++i) worst = std::max(worst, distance(cr.evaluate(cr.knots[i]), p[i]));
		CHECK(worst < 1e-12);
		// Clamped outside [t_begin, t_end].
		CHECK(distance(cr.evaluate(cr.t_begin() - 5), p.front()) < 1e-12);
		CHECK(distance(cr.evaluate(cr.t_end() + 5), p.back()) < 1e-12);
		// C1: the tangent is continuous across each interior knot.
		double jump = 0;
		for (size_t i = 1; i + 1 < p.size(); ++i) {
			double t = cr.knots[i], e = 1e-9 * (cr.knots[i + 1] - cr.knots[i - 1]);
			jump = std::max(jump, distance(cr.evaluate(t - e, 1), cr.evaluate(t + e, 1)) /
			                          std::max(1.0, length(cr.evaluate(t, 1))));
		}
		CHECK(jump < 1e-6);
	}
}

TEST_CASE("curves: Catmull-Rom first and second derivatives match finite differences") {
	Rng rng(24);
	Arena arena(nullptr);
	std::vector<Vec3> p = random_points(rng, 10, 1);
	for (double alpha : {0.0, 0.5, 1.0}) {
		CatmullRom cr;
		REQUIRE(catmull_rom_build(arena, p.data(), p.size(), alpha, cr));
		double worst1 = 0, worst2 = 0;
		for (size_t i = 0; i + 1 < p.size(); ++i) {
			double a = cr.knots[i], b = cr.knots[i + 1];
			// Interior points of each segment (the second derivative jumps at knots).
			for (double f : {0.2, 0.5, 0.8}) {
				double t = a + f * (b - a), h = 1e-5 * (b - a);
				Vec3 d1 = cr.evaluate(t, 1), d2 = cr.evaluate(t, 2);
				Vec3 fd1 = (cr.evaluate(t + h) - cr.evaluate(t - h)) * (1 / (2 * h));
				Vec3 fd2 = (cr.evaluate(t + h, 1) - cr.evaluate(t - h, 1)) * (1 / (2 * h));
				worst1 = std::max(worst1, distance(fd1, d1) / std::max(1.0, length(d1)));
				worst2 = std::max(worst2, distance(fd2, d2) / std::max(1.0, length(d2)));
			}
		}
		CHECK(worst1 < 1e-6);
		CHECK(worst2 < 1e-6);
	}
}

TEST_CASE("curves: Catmull-Rom reproduces quadratics (uniform) and lines (chordal); collinear means zero curvature") {
	Arena arena(nullptr);
	// Uniform knots on samples of f(t) = (t, t^2, 1 - t): interior segments are exactly the quadratic.
	std::vector<Vec3> q;
	for (int i = 0; i < 7; ++i) q.push_back(Vec3(i, double(i) * i, 1 - i));
	CatmullRom uq;
	REQUIRE(catmull_rom_build(arena, q.data(), q.size(), 0.0, uq));
	double worst = 0, worst_d = 0, worst_dd = 0;
	for (int k = 1; k <= 40; ++k) {
		double t = 1 + k * 0.1; // (1, 5]: segments 1..4 have real neighbours on both sides
		worst = std::max(worst, distance(uq.evaluate(t), Vec3(t, t * t, 1 - t)));
		worst_d = std::max(worst_d, distance(uq.evaluate(t, 1), Vec3(1, 2 * t, -1)));
		worst_dd = std::max(worst_dd, distance(uq.evaluate(t, 2), Vec3(0, 2, 0)));
	}
	CHECK(worst < 1e-12);
	CHECK(worst_d < 1e-12);
	CHECK(worst_dd < 1e-11);

	// Chordal knots on irregularly spaced collinear points: the curve is the line, traversed at unit speed.
	Vec3 a(1, 2, 3), dir = normalize(Vec3(2, -1, 2));
	double s[6] = {0, 0.1, 1.5, 1.7, 4.0, 4.05};
	std::vector<Vec3> l;
	for (double x : s) l.push_back(a + dir * x);
	for (double alpha : {0.0, 0.5, 1.0}) {
		CatmullRom cl;
		REQUIRE(catmull_rom_build(arena, l.data(), l.size(), alpha, cl));
		double off_line = 0, kappa = 0;
		for (int k = 0; k <= 100; ++k) {
			double t = cl.t_begin() + (cl.t_end() - cl.t_begin()) * k / 100.0;
			off_line = std::max(off_line, length(reject(cl.evaluate(t) - a, dir)));
			kappa = std::max(kappa, cl.curvature(t));
		}
		CHECK(off_line < 1e-12);
		CHECK(kappa < 1e-9);
		if (alpha == 1.0) {
			double worst_pos = 0, worst_speed = 0;
			for (int k = 0; k <= 100; ++k) {
				double t = cl.t_end() * k / 100.0;
				worst_pos = std::max(worst_pos, distance(cl.evaluate(t), a + dir * t));
				worst_speed = std::max(worst_speed, distance(cl.evaluate(t, 1), dir));
			}
			CHECK(worst_pos < 1e-12);
			CHECK(worst_speed < 1e-12);
		}
	}
	// Degenerate inputs: one point is constant, repeated points do not produce NaN.
	CatmullRom one, rep;
	REQUIRE(catmull_rom_build(arena, q.data(), 1, 0.5, one));
	CHECK(distance(one.evaluate(0.3), q[0]) == 0);
	Vec3 dup[3] = {Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(2, 1, 1)};
	REQUIRE(catmull_rom_build(arena, dup, 3, 1.0, rep));
	Vec3 mid = rep.evaluate(0.5);
	CHECK(std::isfinite(mid.x + mid.y + mid.z));
	CHECK(distance(rep.evaluate(rep.t_end()), dup[2]) < 1e-15);
}

TEST_CASE("curves: fit_line recovers the direction and a point of a noisy line") {
	Rng rng(25);
	Vec3 p0(-4, 2, 7), d = normalize(Vec3(0.3, -0.9, 0.2));
	std::vector<Vec3> pts;
	for (int i = 0; i < 400; ++i)
		pts.push_back(p0 + d * rng.uniform(-10, 10) + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.01);
	Line3 l = fit_line(pts.data(), nullptr, pts.size());
	CHECK(fabs(dot(l.direction, d)) > 1 - 1e-6);
	CHECK(length(l.direction) == doctest::Approx(1).epsilon(1e-14));
	CHECK(length(reject(l.point - p0, d)) < 0.005);
	// Exact points: exact line.
	Vec3 ex[3] = {p0, p0 + d, p0 + d * 5};
	Line3 e = fit_line(ex, nullptr, 3);
	CHECK(fabs(dot(e.direction, d)) == doctest::Approx(1).epsilon(1e-14));
	CHECK(length(reject(e.point - p0, d)) < 1e-14);
}

inline std::vector<Vec2> arc(Vec2 c, double r, double a0, double a1, int n, Rng* rng, double sigma) {
	std::vector<Vec2> p;
	for (int i = 0; i < n; ++i) {
		double a = a0 + (a1 - a0) * i / (n - 1);
		double rr = r + (rng ? rng->normal() * sigma : 0);
		p.push_back(Vec2(c.x + rr * cos(a), c.y + rr * sin(a)));
	}
	return p;
}

TEST_CASE("curves: fit_circle recovers centre and radius of exact and noisy arcs, rejects collinear points") {
	Circle2 c;
	Vec2 centre(1000.5, -250.25);
	// Exact full, half and quarter circles: to 1e-9 of the radius.
	for (double span : {2 * kPi, kPi, 0.5 * kPi}) {
		std::vector<Vec2> p = arc(centre, 3.0, 0.3, 0.3 + span, 40, nullptr, 0);
		REQUIRE(fit_circle(p.data(), p.size(), c));
		CHECK(length(c.center - centre) < 3e-9);
		CHECK(c.radius == doctest::Approx(3.0).epsilon(1e-9));
	}
	// Three points determine the circle.
	Vec2 three[3] = {Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0)};
	REQUIRE(fit_circle(three, 3, c));
	CHECK(length(c.center) < 1e-12);
	CHECK(c.radius == doctest::Approx(1).epsilon(1e-12));
	// Noise of 0.5% of r (fixed seed): half circle to 1% of r, quarter circle to 3% of r.
	Rng rng(26);
	std::vector<Vec2> half = arc(Vec2(2, 3), 0.5, 0, kPi, 200, &rng, 0.0025);
	REQUIRE(fit_circle(half.data(), half.size(), c));
	CHECK(length(c.center - Vec2(2, 3)) < 0.005);
	CHECK(c.radius == doctest::Approx(0.5).epsilon(0.01));
	std::vector<Vec2> quarter = arc(Vec2(-1, 4), 2.0, 1.0, 1.0 + 0.5 * kPi, 200, &rng, 0.01);
	REQUIRE(fit_circle(quarter.data(), quarter.size(), c));
	CHECK(length(c.center - Vec2(-1, 4)) < 0.06);
	CHECK(c.radius == doctest::Approx(2.0).epsilon(0.03));
	// Collinear, coincident or too few points: rejected.
	Vec2 line[5] = {Vec2(0, 0), Vec2(1, 1), Vec2(2, 2), Vec2(3, 3), Vec2(-7, -7)};
	CHECK_FALSE(fit_circle(line, 5, c));
	Vec2 same[4] = {Vec2(1, 1), Vec2(1, 1), Vec2(1, 1), Vec2(1, 1)};
	CHECK_FALSE(fit_circle(same, 4, c));
	CHECK_FALSE(fit_circle(three, 2, c));
}

} // namespace skelfit_itest
