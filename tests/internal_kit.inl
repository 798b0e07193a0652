// Geometry kit: arena and buffers, vector helpers, symmetric eigen-decompositions, PCA.

namespace skelfit_itest {

using namespace skelfit;

// Reconstruction error max |A - V diag V^T| of a 3x3 eigen-decomposition.
inline double reconstruction_error3(const Mat3& a, const Eigen3& e) {
	double err = 0;
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j) {
			double s = 0;
			for (int k = 0; k < 3; ++k) s += e.values[k] * e.vectors[k][i] * e.vectors[k][j];
			err = std::max(err, fabs(s - a.m[i][j]));
		}
	return err;
}

// Max deviation of V^T V from the identity.
inline double orthonormality_error3(const Eigen3& e) {
	double err = 0;
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j) err = std::max(err, fabs(dot(e.vectors[i], e.vectors[j]) - (i == j ? 1.0 : 0.0)));
	return err;
}

// A random rotation (orthonormal, det +1) from a random unit quaternion.
inline Mat3 random_rotation(Rng& rng) {
	double q[4], n = 0;
	for (double& x : q) {
		x = rng.normal();
		n += x * x;
	}
	n = sqrt(n);
	double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
	Mat3 r;
	r.m[0][0] = 1 - 2 * (y * y + z * z);
	r.m[0][1] = 2 * (x * y - z * w);
	r.m[0][2] = 2 * (x * z + y * w);
	r.m[1][0] = 2 * (x * y + z * w);
	r.m[1][1] = 1 - 2 * (x * x + z * z);
	r.m[1][2] = 2 * (y * z - x * w);
	r.m[2][0] = 2 * (x * z - y * w);
	r.m[2][1] = 2 * (y * z + x * w);
	r.m[2][2] = 1 - 2 * (x * x + y * y);
	return r;
}

// R diag(d) R^T.
inline Mat3 with_eigenvalues(const Mat3& r, double d0, double d1, double d2) {
	double d[3] = {d0, d1, d2};
	Mat3 a;
	for (int i = 0; i < 3; ++i)
		for (int j = 0; j < 3; ++j)
			for (int k = 0; k < 3; ++k) a.m[i][j] += r.m[i][k] * d[k] * r.m[j][k];
	return a;
}

// Checks the contract of eigen_symmetric3 on `a`; returns the decomposition for further checks.
inline Eigen3 check_eigen3(const Mat3& a, double tol) {
	Eigen3 e = eigen_symmetric3(a);
	CHECK(reconstruction_error3(a, e) <= tol);
	CHECK(orthonormality_error3(e) <= 1e-12);
	CHECK(dot(cross(e.vectors[0], e.vectors[1]), e.vectors[2]) == doctest::Approx(1.0).epsilon(1e-12));
	CHECK(e.values[0] >= e.values[1]);
	CHECK(e.values[1] >= e.values[2]);
	return e;
}

TEST_CASE("kit: Buf growth keeps its contents and the arena returns every block to the allocator") {
	CountingAllocator counter;
	skelfit_allocator cb = counter.callbacks();
	{
		Arena arena(&cb);
		Buf<uint32_t> b(arena);
		size_t growths = 0, last_capacity = 0;
		for (uint32_t i = 0; i < 10000; ++i) {
			REQUIRE(b.push_back(i * 7u + 1u));
			if (b.capacity != last_capacity) {
				++growths;
				last_capacity = b.capacity;
			}
		}
		CHECK(b.size() == 10000);
		bool same = true;
		for (uint32_t i = 0; i < 10000; ++i) same = same && b[i] == i * 7u + 1u;
		CHECK(same);
		// Capacity at least doubles: 10000 elements need few growths (8, 24, 56, ... ~ log2(10000/8) + 1).
		CHECK(growths <= 12);
		// Old blocks are released on growth: only the current block is live.
		CHECK(arena.bytes == b.capacity * sizeof(uint32_t));
		CHECK(counter.allocations - counter.deallocations == 1);
		CHECK(arena.peak >= arena.bytes);
		CHECK_FALSE(arena.failed);
		Buf<double> other(arena);
		REQUIRE(other.resize(100));
		CHECK(counter.allocations - counter.deallocations == 2);
	}
	CHECK(counter.allocations > 2);
	CHECK(counter.allocations == counter.deallocations);
	CHECK(counter.live_bytes == 0);
}

TEST_CASE("kit: a failing allocator sets arena.failed and Buf keeps its size and contents") {
	CountingAllocator counter;
	counter.fail_from = 3; // the first three blocks succeed: capacities 8, 24, 56
	skelfit_allocator cb = counter.callbacks();
	{
		Arena arena(&cb);
		Buf<int> b(arena);
		int pushed = 0;
		for (int i = 0; i < 1000; ++i)
			if (b.push_back(i * i)) ++pushed;
		CHECK(arena.failed);
		CHECK(pushed == 56);
		CHECK(b.size() == 56);
		CHECK(b.capacity == 56);
		bool same = true;
		for (int i = 0; i < 56; ++i) same = same && b[size_t(i)] == i * i;
		CHECK(same);
		// The failure is sticky: no later request reaches the allocator.
		long calls = counter.calls;
		CHECK(arena.allocate(16) == nullptr);
		CHECK_FALSE(b.reserve(1000));
		CHECK(counter.calls == calls);
		// Shrinking within capacity still works after the failure.
		CHECK(b.resize(10));
		CHECK(b.size() == 10);
		CHECK(b[9] == 81);
	}
	CHECK(counter.allocations == 3);
	CHECK(counter.allocations == counter.deallocations);
	CHECK(counter.live_bytes == 0);
}

TEST_CASE("kit: oversized requests fail without reaching the allocator; default allocator without callbacks") {
	CountingAllocator counter;
	skelfit_allocator cb = counter.callbacks();
	{
		Arena arena(&cb);
		CHECK(arena.allocate(SIZE_MAX - 8) == nullptr);
		CHECK(arena.failed);
		CHECK(counter.calls == 0);
	}
	// Half-set callbacks fall back to malloc/free.
	skelfit_allocator half = cb;
	half.deallocate = nullptr;
	{
		Arena arena(&half);
		void* p = arena.allocate(100);
		CHECK(p != nullptr);
		CHECK(arena.bytes == 100);
		arena.release(p);
		CHECK(arena.bytes == 0);
		CHECK(arena.peak == 100);
	}
	CHECK(counter.calls == 0);
	Arena plain(nullptr);
	void* q = plain.allocate(24);
	CHECK(q != nullptr);
	CHECK(reinterpret_cast<uintptr_t>(q) % 16 == 0);
}

TEST_CASE("kit: arena release unlinks blocks in any order and tracks live bytes") {
	CountingAllocator counter;
	skelfit_allocator cb = counter.callbacks();
	{
		Arena arena(&cb);
		void* p[5];
		for (int i = 0; i < 5; ++i) p[i] = arena.allocate(size_t(10 * (i + 1)));
		CHECK(arena.bytes == 150);
		arena.release(p[2]); // middle
		arena.release(p[4]); // head (most recent)
		arena.release(p[0]); // tail (oldest)
		CHECK(arena.bytes == 20 + 40);
		CHECK(counter.deallocations == 3);
		arena.release(nullptr);
		CHECK(counter.deallocations == 3);
		void* r = arena.allocate(7);
		CHECK(arena.bytes == 67);
		CHECK(arena.peak == 150);
		memset(r, 0xAB, 7);
	}
	CHECK(counter.allocations == 6);
	CHECK(counter.deallocations == 6);
}

TEST_CASE("kit: Buf resize zero-fills, move transfers ownership, clear keeps capacity") {
	CountingAllocator counter;
	skelfit_allocator cb = counter.callbacks();
	{
		Arena arena(&cb);
		Buf<double> a(arena);
		REQUIRE(a.resize(5));
		for (size_t i = 0; i < 5; ++i) a[i] = double(i) + 0.5;
		REQUIRE(a.resize(3));
		REQUIRE(a.resize(40));
		CHECK(a[2] == 2.5);
		bool zeros = true;
		for (size_t i = 3; i < 40; ++i) zeros = zeros && a[i] == 0.0;
		CHECK(zeros);
		Buf<double> b(static_cast<Buf<double>&&>(a));
		CHECK(a.size() == 0);
		CHECK(a.data == nullptr);
		CHECK(b.size() == 40);
		CHECK(b[1] == 1.5);
		Buf<double> c(arena);
		REQUIRE(c.push_back(9));
		long before = counter.deallocations;
		c = static_cast<Buf<double>&&>(b); // c's own block is released
		CHECK(counter.deallocations == before + 1);
		CHECK(c.size() == 40);
		CHECK(c.back() == 0.0);
		size_t cap = c.capacity;
		c.clear();
		CHECK(c.empty());
		CHECK(c.capacity == cap);
		Buf<int> unattached;
		CHECK_FALSE(unattached.reserve(1));
		CHECK_FALSE(unattached.push_back(1));
		CHECK(unattached.size() == 0);
	}
	CHECK(counter.allocations == counter.deallocations);
}

TEST_CASE("kit: vector helpers: cross, normalize, reject, any_orthogonal") {
	Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
	CHECK(length(cross(x, y) - z) == 0.0);
	CHECK(length(cross(y, z) - x) == 0.0);
	CHECK(dot(Vec3(1, 2, 3), Vec3(-4, 5, 0.5)) == doctest::Approx(7.5).epsilon(1e-15));
	CHECK(length(normalize(Vec3())) == 0.0);
	CHECK(length(normalize(Vec3(3, -4, 12))) == doctest::Approx(1.0).epsilon(1e-15));
	CHECK(distance(Vec3(1, 1, 1), Vec3(4, 5, 1)) == doctest::Approx(5.0).epsilon(1e-15));
	Vec3 r = reject(Vec3(2, 3, 4), normalize(Vec3(1, 1, 0)));
	CHECK(fabs(dot(r, normalize(Vec3(1, 1, 0)))) < 1e-15);
	CHECK(r.z == doctest::Approx(4.0));
	CHECK(length(lerp(Vec3(0, 0, 0), Vec3(2, 4, 6), 0.25) - Vec3(0.5, 1, 1.5)) < 1e-15);
	Vec2 a(3, 1), b(-1, 2);
	CHECK(cross(a, b) == doctest::Approx(7.0));
	CHECK(dot(a, b) == doctest::Approx(-1.0));
	CHECK(length(Vec2(3, 4)) == doctest::Approx(5.0));
	// any_orthogonal gives a unit vector orthogonal to n, for axes and random directions alike.
	Rng rng(7);
	double worst_dot = 0, worst_len = 0;
	Vec3 dirs[6] = {x, y, z, -x, -y, -z};
	for (int i = 0; i < 206; ++i) {
		Vec3 n = i < 6 ? dirs[i] : normalize(Vec3(rng.normal(), rng.normal(), rng.normal()));
		Vec3 o = any_orthogonal(n);
		worst_dot = std::max(worst_dot, fabs(dot(o, n)));
		worst_len = std::max(worst_len, fabs(length(o) - 1));
	}
	CHECK(worst_dot < 1e-15);
	CHECK(worst_len < 1e-15);
	Mat3 i3 = Mat3::identity();
	CHECK(length(i3 * Vec3(1, 2, 3) - Vec3(1, 2, 3)) == 0.0);
	CHECK(length(i3.col(1) - y) == 0.0);
}

TEST_CASE("kit: eigen_symmetric2 reconstructs random symmetric matrices") {
	Rng rng(2);
	double worst = 0, worst_orth = 0;
	bool sorted = true;
	for (int k = 0; k < 500; ++k) {
		double a = rng.uniform(-3, 3), b = rng.uniform(-3, 3), c = rng.uniform(-3, 3);
		Eigen2 e = eigen_symmetric2(a, b, c);
		sorted = sorted && e.values[0] >= e.values[1];
		for (int i = 0; i < 2; ++i) {
			Vec2 v = e.vectors[i];
			// A v = lambda v
			Vec2 av(a * v.x + b * v.y, b * v.x + c * v.y);
			worst = std::max(worst, length(av - v * e.values[i]));
			worst_orth = std::max(worst_orth, fabs(length(v) - 1));
		}
		worst_orth = std::max(worst_orth, fabs(dot(e.vectors[0], e.vectors[1])));
		// Trace and determinant are preserved.
		CHECK(e.values[0] + e.values[1] == doctest::Approx(a + c).epsilon(1e-12).scale(3));
	}
	CHECK(sorted);
	CHECK(worst < 1e-12);
	CHECK(worst_orth < 1e-14);
}

TEST_CASE("kit: eigen_symmetric2 on diagonal, repeated, zero and negative matrices") {
	Eigen2 d = eigen_symmetric2(1, 0, 5);
	CHECK(d.values[0] == doctest::Approx(5));
	CHECK(d.values[1] == doctest::Approx(1));
	CHECK(fabs(d.vectors[0].y) == doctest::Approx(1));
	CHECK(fabs(d.vectors[1].x) == doctest::Approx(1));
	Eigen2 rep = eigen_symmetric2(2, 0, 2);
	CHECK(rep.values[0] == 2);
	CHECK(rep.values[1] == 2);
	CHECK(rep.vectors[0].x == 1);
	CHECK(rep.vectors[1].y == 1);
	Eigen2 z = eigen_symmetric2(0, 0, 0);
	CHECK(z.values[0] == 0);
	CHECK(z.values[1] == 0);
	CHECK(length(z.vectors[0]) == doctest::Approx(1));
	CHECK(dot(z.vectors[0], z.vectors[1]) == 0);
	// [[-1, 2], [2, -4]]: eigenvalues 0 and -5, major vector along (2, 1).
	Eigen2 n = eigen_symmetric2(-1, 2, -4);
	CHECK(n.values[0] == doctest::Approx(0).scale(1));
	CHECK(n.values[1] == doctest::Approx(-5));
	CHECK(fabs(cross(n.vectors[0], Vec2(2, 1))) < 1e-12);
	// Off-diagonal only: eigenvalues +-3 along the diagonals.
	Eigen2 o = eigen_symmetric2(0, -3, 0);
	CHECK(o.values[0] == doctest::Approx(3));
	CHECK(o.values[1] == doctest::Approx(-3));
	CHECK(fabs(o.vectors[0].x + o.vectors[0].y) < 1e-15);
}

TEST_CASE("kit: eigen_symmetric3 reconstructs random symmetric matrices, vectors orthonormal and right-handed") {
	Rng rng(3);
	for (int k = 0; k < 300; ++k) {
		Mat3 a;
		for (int i = 0; i < 3; ++i)
			for (int j = i; j < 3; ++j) a.m[i][j] = a.m[j][i] = rng.uniform(-1, 1);
		check_eigen3(a, 1e-12);
		// Known spectrum with a random rotation: values reproduced.
		Mat3 r = random_rotation(rng);
		double v0 = rng.uniform(-2, 2), v1 = rng.uniform(-2, 2), v2 = rng.uniform(-2, 2);
		double sorted[3] = {v0, v1, v2};
		std::sort(sorted, sorted + 3, [](double p, double q) { return p > q; });
		Eigen3 e = check_eigen3(with_eigenvalues(r, v0, v1, v2), 1e-12);
		for (int i = 0; i < 3; ++i) CHECK(e.values[i] == doctest::Approx(sorted[i]).epsilon(1e-12).scale(2));
	}
}

TEST_CASE("kit: eigen_symmetric3 on diagonal, repeated, zero and negative-definite matrices") {
	Mat3 d;
	d.m[0][0] = 3;
	d.m[1][1] = -1;
	d.m[2][2] = 2;
	Eigen3 e = check_eigen3(d, 0);
	CHECK(e.values[0] == 3);
	CHECK(e.values[1] == 2);
	CHECK(e.values[2] == -1);
	CHECK(fabs(e.vectors[0].x) == 1);
	CHECK(fabs(e.vectors[1].z) == 1);
	CHECK(fabs(e.vectors[2].y) == 1);

	Rng rng(4);
	Mat3 r = random_rotation(rng);
	// Two equal eigenvalues: the single one's vector is determined, the pair spans the rest.
	Eigen3 two = check_eigen3(with_eigenvalues(r, 5, 2, 2), 1e-12);
	CHECK(two.values[0] == doctest::Approx(5).epsilon(1e-13));
	CHECK(two.values[1] == doctest::Approx(2).epsilon(1e-13));
	CHECK(two.values[2] == doctest::Approx(2).epsilon(1e-13));
	CHECK(fabs(dot(two.vectors[0], r.col(0))) == doctest::Approx(1).epsilon(1e-12));
	Eigen3 low = check_eigen3(with_eigenvalues(r, 1, 1, -4), 1e-12);
	CHECK(low.values[2] == doctest::Approx(-4).epsilon(1e-13));
	CHECK(fabs(dot(low.vectors[2], r.col(2))) == doctest::Approx(1).epsilon(1e-12));
	// All three equal.
	Mat3 four = with_eigenvalues(Mat3::identity(), 4, 4, 4);
	Eigen3 all = check_eigen3(four, 0);
	for (int i = 0; i < 3; ++i) CHECK(all.values[i] == 4);
	Eigen3 all_rot = check_eigen3(with_eigenvalues(r, -7, -7, -7), 1e-12);
	for (int i = 0; i < 3; ++i) CHECK(all_rot.values[i] == doctest::Approx(-7).epsilon(1e-13));
	// Zero matrix.
	Eigen3 zero = check_eigen3(Mat3(), 0);
	for (int i = 0; i < 3; ++i) CHECK(zero.values[i] == 0);
	// Negative definite with distinct values.
	Eigen3 neg = check_eigen3(with_eigenvalues(r, -1, -2, -30), 1e-12);
	CHECK(neg.values[0] == doctest::Approx(-1).epsilon(1e-12));
	CHECK(neg.values[2] == doctest::Approx(-30).epsilon(1e-12));
	CHECK(fabs(dot(neg.vectors[1], r.col(1))) == doctest::Approx(1).epsilon(1e-12));
	// Widely spread magnitudes.
	check_eigen3(with_eigenvalues(r, 1e6, 1, 1e-6), 1e-12 * 1e6);
}

TEST_CASE("kit: pca3 finds the direction of points on a line and the normal of points on a plane") {
	Rng rng(5);
	Vec3 p0(1, -2, 3), d = normalize(Vec3(1, 2, -2));
	std::vector<Vec3> line;
	for (int i = 0; i < 50; ++i) line.push_back(p0 + d * rng.uniform(-5, 5));
	Pca3 p = pca3(line.data(), nullptr, line.size());
	CHECK(fabs(dot(p.eigen.vectors[0], d)) == doctest::Approx(1).epsilon(1e-12));
	CHECK(p.eigen.values[1] < 1e-12);
	CHECK(fabs(p.eigen.values[2]) < 1e-12);
	CHECK(length(reject(p.mean - p0, d)) < 1e-12);
	CHECK(p.weight == 50);

	Vec3 n = normalize(Vec3(-3, 1, 2)), u = any_orthogonal(n), w = cross(n, u);
	std::vector<Vec3> plane;
	for (int i = 0; i < 80; ++i) plane.push_back(Vec3(4, 4, 4) + u * rng.uniform(-3, 3) + w * rng.uniform(-1, 1));
	Pca3 q = pca3(plane.data(), nullptr, plane.size());
	CHECK(fabs(dot(q.eigen.vectors[2], n)) == doctest::Approx(1).epsilon(1e-12));
	CHECK(fabs(dot(q.eigen.vectors[0], u)) > 0.99); // spread 3 along u vs 1 along w
	CHECK(fabs(q.eigen.values[2]) < 1e-12);
	// Variance of a uniform spread on [-3, 3] is 3; 80 samples within 40%.
	CHECK(q.eigen.values[0] == doctest::Approx(3).epsilon(0.4));

	// Weights: the mean is the weighted mean; zero total weight gives the empty result.
	Vec3 pts[3] = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(0, 10, 0)};
	double wts[3] = {2, 1, 1};
	Pca3 wp = pca3(pts, wts, 3);
	CHECK(length(wp.mean - Vec3(2.5, 2.5, 0)) < 1e-14);
	CHECK(wp.weight == 4);
	double zw[3] = {0, 0, 0};
	Pca3 zp = pca3(pts, zw, 3);
	CHECK(zp.weight == 0);
	CHECK(length(zp.mean) == 0);
}

TEST_CASE("kit: Buf refuses element counts whose byte size overflows size_t") {
	// (2^61 + 1) doubles are 2^64 + 8 bytes: the product wraps to 8 and must not be taken as a small request.
	CountingAllocator counter;
	skelfit_allocator cb = counter.callbacks();
	{
		Arena arena(&cb);
		Buf<double> b(arena);
		size_t n = (size_t(1) << 61) + 1;
		bool ok = b.resize(n);
		CHECK_FALSE(ok);
		CHECK(b.size() == 0);
		CHECK(arena.failed);
	}
	CHECK(counter.allocations == counter.deallocations);
}

} // namespace skelfit_itest
