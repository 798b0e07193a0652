/* The README's usage example as a program: fits the skeleton to the triangle mesh of an OBJ file and prints the
 * joints ("name x y z" per line). Build: cc -std=c99 -I. examples/minimal.c build/libskelfit.a -lm
 * Run: minimal MESH.obj (e.g. build/demo_human.obj from make run). Exit 0 on success, 1 on a failed fit, 2 on a
 * file it cannot read. The part between the two markers is the README's snippet, character for character. */
/* README snippet begin */
#include <stdio.h>
#include "skelfit.hpp"

/* Fits the skeleton to a mesh (xyz floats, 3 indices per triangle) and prints its joints. */
int print_skeleton(const uint32_t* indices, size_t index_count, const float* positions, size_t vertex_count) {
	skelfit_joint joints[SKELFIT_JOINT_COUNT];
	uint32_t joint_count = 0;
	skelfit_report report; /* an output only: need not be initialised */
	int32_t status = skelfit_fit(joints, SKELFIT_JOINT_COUNT, &joint_count, indices, index_count, positions,
	                             vertex_count, 3 * sizeof(float), NULL, 0, NULL, &report);
	if (status != SKELFIT_OK) {
		fprintf(stderr, "skelfit: %s (%s)\n", skelfit_status_string(status), report.message);
		return 1;
	}
	for (uint32_t i = 0; i < joint_count; i++)
		printf("%s %g %g %g\n", skelfit_joint_name(joints[i].id), joints[i].position[0], joints[i].position[1],
		       joints[i].position[2]);
	return 0;
}
/* README snippet end */

#include <stdlib.h>
#include <string.h>

/* A growable array of n elements of `size` bytes; 0 when out of memory. */
static int grow(void** data, size_t* capacity, size_t n, size_t size) {
	if (n < *capacity) return 1;
	size_t c = *capacity ? 2 * *capacity : 1024;
	void* p = realloc(*data, c * size);
	if (!p) return 0;
	*data = p;
	*capacity = c;
	return 1;
}

/* The "v x y z" and "f a b c ..." lines of an OBJ file (polygons as fans; v/vt/vn and negative indices). */
static int read_obj(const char* path, float** positions, size_t* vertex_count, uint32_t** indices,
                    size_t* index_count) {
	FILE* f = fopen(path, "r");
	size_t pcap = 0, icap = 0, nv = 0, ni = 0;
	char line[4096];
	int ok = f != NULL;
	*positions = NULL;
	*indices = NULL;
	while (ok && fgets(line, sizeof line, f)) {
		if (line[0] == 'v' && line[1] == ' ') {
			float x, y, z;
			ok = sscanf(line + 2, "%f %f %f", &x, &y, &z) == 3 &&
			     grow((void**)positions, &pcap, 3 * nv + 2, sizeof(float));
			if (ok) {
				(*positions)[3 * nv] = x;
				(*positions)[3 * nv + 1] = y;
				(*positions)[3 * nv + 2] = z;
				nv++;
			}
		} else if (line[0] == 'f' && line[1] == ' ') {
			long corner[3];
			int n = 0;
			char* p = line + 2;
			for (;;) {
				char* end;
				long k = strtol(p, &end, 10);
				if (end == p) break;
				k = k < 0 ? (long)nv + k : k - 1;
				if (k < 0 || (size_t)k >= nv) ok = 0;
				while (*end && *end != ' ' && *end != '\t' && *end != '\n' && *end != '\r') end++; /* /vt/vn */
				p = end;
				if (n < 3) corner[n++] = k;
				else corner[1] = corner[2], corner[2] = k;
				if (n == 3 && ok && grow((void**)indices, &icap, ni + 2, sizeof(uint32_t))) {
					for (int c = 0; c < 3; c++) (*indices)[ni++] = (uint32_t)corner[c];
				} else if (n == 3) {
					ok = 0;
				}
			}
		}
	}
	if (f) fclose(f);
	*vertex_count = nv;
	*index_count = ni;
	return ok;
}

int main(int argc, char** argv) {
	float* positions;
	uint32_t* indices;
	size_t vertex_count, index_count;
	if (argc != 2) {
		fprintf(stderr, "usage: minimal MESH.obj\n");
		return 2;
	}
	if (!read_obj(argv[1], &positions, &vertex_count, &indices, &index_count)) {
		fprintf(stderr, "minimal: cannot read %s\n", argv[1]);
		free(positions);
		free(indices);
		return 2;
	}
	int status = print_skeleton(indices, index_count, positions, vertex_count);
	free(positions);
	free(indices);
	return status;
}
