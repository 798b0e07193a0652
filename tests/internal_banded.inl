// Banded solver: LU with partial pivoting on band storage, and the cyclic tridiagonal solver, against a dense
// Gaussian elimination written here.

namespace skelfit_itest {

using namespace skelfit;

// Dense Gaussian elimination with partial pivoting; a is row-major n x n. Returns false if singular.
inline bool dense_solve(std::vector<double> a, std::vector<double> b, int n, std::vector<double>& x) {
	for (int k = 0; k < n; ++k) {
		int p = k;
		for (int r = k + 1; r < n; ++r)
			if (fabs(a[size_t(r * n + k)]) > fabs(a[size_t(p * n + k)])) p = r;
		if (a[size_t(p * n + k)] == 0) return false;
		for (int c = 0; c < n; ++c) std::swap(a[size_t(k * n + c)], a[size_t(p * n + c)]);
		std::swap(b[size_t(k)], b[size_t(p)]);
		for (int r = k + 1; r < n; ++r) {
			double f = a[size_t(r * n + k)] / a[size_t(k * n + k)];
			for (int c = k; c < n; ++c) a[size_t(r * n + c)] -= f * a[size_t(k * n + c)];
			b[size_t(r)] -= f * b[size_t(k)];
		}
	}
	x.assign(size_t(n), 0);
	for (int k = n - 1; k >= 0; --k) {
		double s = b[size_t(k)];
		for (int c = k + 1; c < n; ++c) s -= a[size_t(k * n + c)] * x[size_t(c)];
		x[size_t(k)] = s / a[size_t(k * n + k)];
	}
	return true;
}

// A random band matrix in dense form (entries in [-1, 1] inside the band) and its band storage.
struct BandSystem {
	int n, kl, ku;
	std::vector<double> dense, band, rhs;
};
inline BandSystem random_band(Rng& rng, int n, int kl, int ku, double diag_scale) {
	BandSystem s{n, kl, ku, {}, {}, {}};
	int w = 2 * kl + ku + 1;
	s.dense.assign(size_t(n * n), 0);
	s.band.assign(size_t(n * w), 0);
	for (int i = 0; i < n; ++i) {
		for (int j = std::max(0, i - kl); j <= std::min(n - 1, i + ku); ++j) {
			double v = rng.uniform(-1, 1);
			if (i == j) v = diag_scale * (v >= 0 ? 1 + v : -1 + v);
			s.dense[size_t(i * n + j)] = v;
			s.band[size_t(i * w + (j - i + kl))] = v;
		}
		s.rhs.push_back(rng.uniform(-1, 1));
	}
	return s;
}

inline double residual(const BandSystem& s, const std::vector<double>& x) {
	double worst = 0;
	for (int i = 0; i < s.n; ++i) {
		double r = -s.rhs[size_t(i)];
		for (int j = 0; j < s.n; ++j) r += s.dense[size_t(i * s.n + j)] * x[size_t(j)];
		worst = std::max(worst, fabs(r));
	}
	return worst;
}

TEST_CASE("banded: solve_banded matches dense elimination on random band systems (kl, ku 0..3, n 1..50)") {
	Rng rng(11);
	int systems = 0, compared = 0;
	double worst_diff = 0, worst_res = 0;
	for (int kl = 0; kl <= 3; ++kl)
		for (int ku = 0; ku <= 3; ++ku)
			for (int n : {1, 2, 3, 5, 8, 13, 21, 34, 50}) {
				BandSystem s = random_band(rng, n, kl, ku, 2.0);
				std::vector<double> x_dense;
				REQUIRE(dense_solve(s.dense, s.rhs, n, x_dense));
				std::vector<double> band = s.band, x = s.rhs;
				bool ok = solve_banded(band.data(), n, kl, ku, x.data());
				CHECK(ok);
				++systems;
				if (!ok) continue;
				double d = 0;
				for (int i = 0; i < n; ++i) d = std::max(d, fabs(x[size_t(i)] - x_dense[size_t(i)]));
				worst_diff = std::max(worst_diff, d / std::max(1.0, max_abs(x_dense)));
				worst_res = std::max(worst_res, residual(s, x));
				++compared;
			}
	CHECK(systems == 144);
	CHECK(compared == 144);
	CHECK(worst_diff < 1e-12);
	CHECK(worst_res < 1e-12);
}

TEST_CASE("banded: solve_banded pivots when the diagonal is tiny") {
	Rng rng(12);
	double worst_diff = 0, worst_res = 0;
	int solved = 0;
	for (int kl = 1; kl <= 3; ++kl)
		for (int ku = 1; ku <= 3; ++ku)
			for (int n : {2, 4, 9, 17, 40}) {
				// Diagonal ~1e-9 against off-diagonals ~1: elimination without row exchanges would lose ~9 digits.
				// (ku = 0 would make the matrix triangular with determinant ~1e-9^n: singular, not a pivoting test.)
				BandSystem s = random_band(rng, n, kl, ku, 1e-9);
				std::vector<double> x_dense;
				// Skip the few draws that are nearly singular (solution norm > 1e4).
				if (!dense_solve(s.dense, s.rhs, n, x_dense) || max_abs(x_dense) > 1e4) continue;
				std::vector<double> band = s.band, x = s.rhs;
				REQUIRE(solve_banded(band.data(), n, kl, ku, x.data()));
				++solved;
				double scale = std::max(1.0, max_abs(x_dense));
				for (int i = 0; i < n; ++i)
					worst_diff = std::max(worst_diff, fabs(x[size_t(i)] - x_dense[size_t(i)]) / scale);
				worst_res = std::max(worst_res, residual(s, x) / scale);
			}
	CHECK(solved >= 38); // of 45 draws
	CHECK(worst_diff < 1e-10);
	CHECK(worst_res < 1e-12);

	// A permutation in disguise: [[0, 1], [1, 0]] x = (2, 3) -> x = (3, 2). Needs a row exchange.
	double band2[2 * 4] = {0, 0, 1, 0, 1, 0, 0, 0}; // kl = 1, ku = 1, W = 4; row i at [i*4 + (j - i + 1)]
	double b2[2] = {2, 3};
	REQUIRE(solve_banded(band2, 2, 1, 1, b2));
	CHECK(b2[0] == doctest::Approx(3).epsilon(1e-15));
	CHECK(b2[1] == doctest::Approx(2).epsilon(1e-15));
}

TEST_CASE("banded: solve_banded reports singular matrices") {
	// All zero.
	double z[3 * 4] = {};
	double b[3] = {1, 2, 3};
	CHECK_FALSE(solve_banded(z, 3, 1, 1, b));
	// Two equal rows: [[1, 1, 0], [1, 1, 0], [0, 1, 1]].
	const int W = 4;
	double band[3 * W] = {};
	auto at = [&](int i, int j) -> double& { return band[i * W + (j - i + 1)]; };
	at(0, 0) = 1;
	at(0, 1) = 1;
	at(1, 0) = 1;
	at(1, 1) = 1;
	at(2, 1) = 1;
	at(2, 2) = 1;
	double c[3] = {1, 1, 1};
	CHECK_FALSE(solve_banded(band, 3, 1, 1, c));
	// A zero column in a diagonal system.
	double diag[3] = {2, 0, 5};
	double d[3] = {1, 1, 1};
	CHECK_FALSE(solve_banded(diag, 3, 0, 0, d));
	// Diagonal system: x = b / d.
	double diag2[3] = {2, -4, 0.5};
	double e[3] = {1, 1, 1};
	REQUIRE(solve_banded(diag2, 3, 0, 0, e));
	CHECK(e[0] == 0.5);
	CHECK(e[1] == -0.25);
	CHECK(e[2] == 2);
}

// Dense form of the cyclic tridiagonal system of solve_cyclic_tridiagonal.
inline std::vector<double> cyclic_dense(const std::vector<double>& sub, const std::vector<double>& diag,
                                        const std::vector<double>& sup, int n) {
	std::vector<double> a(size_t(n * n), 0);
	for (int i = 0; i < n; ++i) {
		a[size_t(i * n + i)] += diag[size_t(i)];
		a[size_t(i * n + (i + n - 1) % n)] += sub[size_t(i)];
		a[size_t(i * n + (i + 1) % n)] += sup[size_t(i)];
	}
	return a;
}

TEST_CASE("banded: solve_cyclic_tridiagonal matches dense elimination") {
	Rng rng(13);
	Arena arena(nullptr);
	double worst = 0;
	int count = 0;
	for (int n = 3; n <= 40; n += 1) {
		std::vector<double> sub, diag, sup, rhs;
		for (int i = 0; i < n; ++i) {
			sub.push_back(rng.uniform(-1, 1));
			sup.push_back(rng.uniform(-1, 1));
			diag.push_back((rng.uniform() < 0.5 ? -1 : 1) * rng.uniform(0.5, 3));
			rhs.push_back(rng.uniform(-5, 5));
		}
		std::vector<double> x_dense;
		if (!dense_solve(cyclic_dense(sub, diag, sup, n), rhs, n, x_dense)) continue;
		std::vector<double> x = rhs;
		bool ok = solve_cyclic_tridiagonal(arena, sub.data(), diag.data(), sup.data(), x.data(), n);
		CHECK(ok);
		if (!ok) continue;
		++count;
		double scale = std::max(1.0, max_abs(x_dense));
		for (int i = 0; i < n; ++i) worst = std::max(worst, fabs(x[size_t(i)] - x_dense[size_t(i)]) / scale);
	}
	CHECK(count == 38);
	CHECK(worst < 1e-10);
	// The periodic B-spline system (1, 4, 1) / 6 with a constant right-hand side: x = rhs.
	std::vector<double> s6(7, 1.0 / 6), d6(7, 4.0 / 6), r6(7, 2.5);
	REQUIRE(solve_cyclic_tridiagonal(arena, s6.data(), d6.data(), s6.data(), r6.data(), 7));
	for (double v : r6) CHECK(v == doctest::Approx(2.5).epsilon(1e-14));
	CHECK_FALSE(arena.failed);
}

TEST_CASE("banded: solve_cyclic_tridiagonal solves a non-singular system whose first diagonal entry is zero") {
	// [[0, 1, 1], [1, 2, 0], [1, 0, 3]] (sub/sup wrap around) is non-singular (det = -5); the Sherman-Morrison
	// split with gamma = -diag[0] divides by zero.
	Arena arena(nullptr);
	std::vector<double> sub = {1, 1, 0}, diag = {0, 2, 3}, sup = {1, 0, 1}, rhs = {2, 3, 4};
	std::vector<double> x_dense;
	REQUIRE(dense_solve(cyclic_dense(sub, diag, sup, 3), rhs, 3, x_dense));
	std::vector<double> x = rhs;
	bool ok = solve_cyclic_tridiagonal(arena, sub.data(), diag.data(), sup.data(), x.data(), 3);
	CHECK(ok);
	for (int i = 0; i < 3; ++i) CHECK(x[size_t(i)] == doctest::Approx(x_dense[size_t(i)]).epsilon(1e-12));
}

} // namespace skelfit_itest
