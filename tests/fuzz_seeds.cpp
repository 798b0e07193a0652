// Writes the seed corpus of `make fuzz` into a folder: OBJ-mode inputs (header byte 0 = 1, then the OBJ text)
// made from the real meshes under DATA/makehuman/corpus when present (at most 3, those up to 128 KiB of text: larger
// ones make a 60-second run spend its time on the seeds), else from the synthetic generator, and body-mode inputs (with
// and without an adversarial part).
//     fuzz_seeds OUT_DIR [DATA_DIR]
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#include <dirent.h>

#include <cstdio>
#include <string>
#include <vector>

#include "tests/synth.hpp"

namespace {

bool write(const std::string& path, const std::vector<unsigned char>& bytes) {
	FILE* f = fopen(path.c_str(), "wb");
	if (!f) return false;
	bool ok = fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
	return fclose(f) == 0 && ok;
}

// The header of an OBJ-mode input: mode 1, stride 12, no hints, no rough skeleton, 46 joints.
std::vector<unsigned char> obj_header() {
	return {1, 0, 0, 0, 0, 0, 0, 0};
}

} // namespace

int main(int argc, char** argv) {
	if (argc < 2) {
		fprintf(stderr, "usage: fuzz_seeds OUT_DIR [DATA_DIR]\n");
		return 2;
	}
	std::string out = argv[1], data = argc > 2 ? argv[2] : "../shared/data";
	int written = 0;
	std::string corpus = data + "/makehuman/corpus";
	if (DIR* d = opendir(corpus.c_str())) {
		std::vector<std::string> names;
		while (dirent* e = readdir(d)) {
			std::string n = e->d_name;
			if (n.size() > 4 && n.compare(n.size() - 4, 4, ".obj") == 0) names.push_back(n);
		}
		closedir(d);
		for (const std::string& n : names) {
			FILE* f = fopen((corpus + "/" + n).c_str(), "rb");
			if (!f) continue;
			std::vector<unsigned char> bytes = obj_header();
			int ch;
			while ((ch = fgetc(f)) != EOF && bytes.size() < (128u << 10) + 8) bytes.push_back((unsigned char)ch);
			bool whole = ch == EOF;
			fclose(f);
			if (whole && written < 3 && write(out + "/real_" + n, bytes)) written++;
		}
	}
	if (written == 0) {
		// No real meshes: a synthetic human of 3,000 triangles as OBJ text.
		skelfit_synth::Params p;
		p.target_triangles = 3000;
		skelfit_synth::Human h = skelfit_synth::generate(p);
		std::string text;
		char line[96];
		for (size_t i = 0; i + 2 < h.positions.size(); i += 3) {
			snprintf(line, sizeof(line), "v %.6g %.6g %.6g\n", h.positions[i], h.positions[i + 1], h.positions[i + 2]);
			text += line;
		}
		for (size_t i = 0; i + 2 < h.indices.size(); i += 3) {
			snprintf(line, sizeof(line), "f %u %u %u\n", h.indices[i] + 1, h.indices[i + 1] + 1, h.indices[i + 2] + 1);
			text += line;
		}
		std::vector<unsigned char> bytes = obj_header();
		bytes.insert(bytes.end(), text.begin(), text.end());
		if (write(out + "/synthetic_human.obj", bytes)) written++;
	}
	// Body mode (tubes; with an adversarial part: a fan, shells, pillars, a slab), a few shapes each.
	for (int k = 0; k < 8; ++k) {
		std::vector<unsigned char> b = {(unsigned char)(k < 4 ? 2 : 6), 16, 1, 0, 0, 0, 0, 0};
		unsigned char shape[] = {8, 3, 60, 0, 20, 128, 0, 0, 120, 128, 128, 128};
		b.insert(b.end(), shape, shape + sizeof(shape));
		b.push_back(0); // no noise
		b.push_back(0); // not flattened
		unsigned char part[] = {(unsigned char)(k % 4), 200, 40, 100, 60, 90, 7};
		b.insert(b.end(), part, part + sizeof(part));
		if (write(out + "/body_" + std::to_string(k), b)) written++;
	}
	printf("fuzz_seeds: %d seeds in %s\n", written, out.c_str());
	return written > 0 ? 0 : 1;
}
