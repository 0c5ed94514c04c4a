// A C-ABI session on one of the test rooms: a context, the room as a scene
// and default options, released in reverse order after each test.
#pragma once

#include <vector>

#include <gtest/gtest.h>

#include "lightopt.h"
#include "mesh_builder.h"

namespace lightopt::test {

class CapiSession : public ::testing::Test {
protected:
    // Call from the test class's SetUp().
    void open(const Mesh &mesh) {
        ASSERT_EQ(lo_context_create(&ctx), LO_OK);
        ASSERT_EQ(lo_scene_create(ctx, mesh.vertexCount(), mesh.positions.data(), mesh.normals.data(),
                                  mesh.albedo.data(), mesh.target.data(), mesh.weight.data(),
                                  mesh.triangles.size() / 3, mesh.triangles.data(), &scene),
                  LO_OK)
            << lo_last_error(ctx);
        ASSERT_EQ(lo_options_create(ctx, &options), LO_OK);
    }
    void TearDown() override {
        lo_options_destroy(options);
        lo_scene_destroy(scene);
        lo_context_destroy(ctx);
    }
    void set(const char *name, const char *value) {
        ASSERT_EQ(lo_options_set(options, name, value), LO_OK) << lo_last_error(ctx);
    }

    lo_context *ctx = nullptr;
    lo_scene *scene = nullptr;
    lo_options *options = nullptr;
};

// An lo_build_progress_fn's reports, and a cancel: the first report above
// cancel_above stops the build.
struct ProgressLog {
    std::vector<double> fractions;
    double cancel_above = 2.0;
};

inline int logProgress(double fraction, void *user_data) {
    auto *log = static_cast<ProgressLog *>(user_data);
    log->fractions.push_back(fraction);
    return fraction > log->cancel_above;
}

}  // namespace lightopt::test
