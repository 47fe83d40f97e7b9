// The normals kernels (face pass + vertex gather) against core/normals.h on the same
// blended frame: equal within 1e-6, the same bits on every run. Skipped without a GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "core/normals.h"
#include "core/thread_pool.h"
#include "core/timeline.h"
#include "core/triangulate.h"
#include "cuda/cuda_backend.h"
#include "samples/figure/figure.h"
#include "tests/cuda/need_gpu.h"

namespace kb {
namespace {

TEST(CudaNormalsGpu, EqualTheCpuNormalsOfEveryFrame) {
    KB_NEED_GPU();
    FigureOptions o;
    o.keyframes = 7;
    o.target_vertices = 30000;
    PoseSet poses = make_figure_pose_set(o);
    const size_t m = poses.vertex_count();
    std::vector<uint32_t> tris =
        triangulate(poses.positions[0].data(), m, poses.face_offsets, poses.face_indices);

    CudaBackend gpu(poses);
    gpu.set_triangles(tris);
    ThreadPool pool(4);
    auto cpu = make_cpu_backend(poses, pool);
    Timeline timeline = make_timeline(poses.keyframe_count(), 0, {}, 30);
    std::vector<float> gp(3 * m), gc(4 * m), gn(3 * m), cp(3 * m), cc(4 * m), again(3 * m);
    for (int64_t f = 0; f < timeline.frame_count(); f += 4) {
        auto w = scheme_weights(Scheme::catmull_rom, timeline.key_times, timeline.frame_time(f));
        gpu.blend_with_normals(w, gp.data(), gc.data(), gn.data());
        cpu->blend(w, cp.data(), cc.data());
        ASSERT_EQ(gp, cp) << "frame " << f;
        std::vector<float> cn = vertex_normals(cp.data(), m, tris);
        for (size_t i = 0; i < cn.size(); ++i)
            ASSERT_NEAR(gn[i], cn[i], 1e-6f) << "frame " << f << " float " << i;
        EXPECT_EQ(gn, cn) << "frame " << f << ": within 1e-6 but not bit-identical";
        gpu.blend_with_normals(w, gp.data(), gc.data(), again.data());
        ASSERT_EQ(again, gn) << "deterministic: the same bits on every run";
    }
    EXPECT_GT(gpu.transfers().topology_bytes, 0u);
}

TEST(CudaNormalsGpu, DegenerateAndUnusedVerticesGetTheFallback) {
    KB_NEED_GPU();
    // Vertex 3 is in no triangle; triangle 1 has zero area.
    PoseSet poses;
    for (int k = 0; k < 2; ++k) {
        Mesh mesh;
        mesh.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5, 2, 0, 0};
        mesh.face_offsets = {0, 3};
        mesh.face_indices = {0, 1, 2};
        add_pose(poses, std::move(mesh), "p" + std::to_string(k));
    }
    std::vector<uint32_t> tris = {0, 1, 2, 0, 1, 4};
    CudaBackend gpu(poses);
    gpu.set_triangles(tris);
    std::vector<float> pos(15), normals(15);
    gpu.blend_with_normals({{0, 0.5}, {1, 0.5}}, pos.data(), nullptr, normals.data());
    std::vector<float> cpu = vertex_normals(pos.data(), 5, tris);
    EXPECT_EQ(normals, cpu);
    EXPECT_EQ(normals[9], 0.0f);
    EXPECT_EQ(normals[10], 0.0f);
    EXPECT_EQ(normals[11], 1.0f);
    EXPECT_EQ(normals[2], 1.0f);  // the triangle's own normal, +Z
}

}  // namespace
}  // namespace kb
