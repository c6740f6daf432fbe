// Xia's thinning (thesis section 3.2.1): hand-checked small cases in the
// spirit of Figure 3.10's narrative, then the property suite of
// ../shared/docs/vision-v4l2.md section 1.4 on drawn and random shapes.
#include <CppUTest/TestHarness.h>

#include <vector>

#include "unit/app/thinning_properties.hpp"
#include "vision/thinning.hpp"

using app::vision::ThinStats;
using app::vision::XiaOptions;
using app::vision::xia_thin;
using thin_test::Mask;

namespace {

// Large: static, shared by the tests (each call re-initialises it).
app::vision::XiaWorkspace g_workspace;
app::vision::XiaFrameWorkspace g_frame_workspace;

Mask thinned(const Mask& in, const XiaOptions& options = XiaOptions{}) {
    Mask out = in;
    (void)xia_thin(out.view(), g_workspace, options);
    return out;
}

XiaOptions one_raw_pass() {
    XiaOptions options;
    options.one_pixel_wide = false;
    options.max_passes = 1;
    return options;
}

// Every property of a skeleton, with a message naming the one that failed.
void check_skeleton_properties(const char* name, const Mask& in) {
    const Mask out = thinned(in);
    const std::string what(name);
    CHECK_TEXT(thin_test::is_subset(out, in), (what + ": skeleton not inside the input").c_str());
    LONGS_EQUAL_TEXT(thin_test::objects(in), thin_test::objects(out), (what + ": objects").c_str());
    LONGS_EQUAL_TEXT(thin_test::holes(in), thin_test::holes(out), (what + ": holes").c_str());
    LONGS_EQUAL_TEXT(0, thin_test::count_reducible_2x2_blocks(out), (what + ": not one pixel wide").c_str());
    CHECK_TEXT(thinned(out) == out, (what + ": thinning the skeleton changed it").c_str());
}

Mask bar(int thickness, double angle_deg) {
    Mask m(90, 70);
    const double a = angle_deg * M_PI / 180.0;
    thin_test::draw_thick_segment(m, 45 - 28 * std::cos(a), 35 - 28 * std::sin(a), 45 + 28 * std::cos(a),
                                  35 + 28 * std::sin(a), thickness);
    return m;
}

}  // namespace

// ---- hand-checked cases ----------------------------------------------------------------------

TEST_GROUP(XiaThinning) {};

TEST(XiaThinning, LeavesAnEmptyImageEmpty) {
    Mask m(12, 9);
    const Mask out = thinned(m);
    LONGS_EQUAL(0, out.count());
}

TEST(XiaThinning, KeepsASinglePixel) {
    Mask m(5, 5);
    m.at(2, 2) = 1;
    CHECK(thinned(m) == m);
}

TEST(XiaThinning, KeepsASinglePixelInTheImageCorner) {
    Mask m(4, 3);
    m.at(0, 0) = 1;
    CHECK(thinned(m) == m);
}

TEST(XiaThinning, LeavesAOnePixelHorizontalLineUnchanged) {
    const Mask m = thin_test::from_rows({".......", ".#####.", "......."});
    CHECK(thinned(m) == m);
}

TEST(XiaThinning, LeavesAOnePixelStaircaseUnchanged) {
    // 4-connected: each corner pixel is visited once, from the convex side,
    // and kept because the concave side's potential sector reaches it.
    const Mask m = thin_test::from_rows({"##....", ".##...", "..##..", "...##.", "....##"});
    CHECK(thinned(m) == m);
}

TEST(XiaThinning, ThinsAThreeByThreeBlockToItsCentreInOnePass) {
    // Figure 3.10's narrative on the smallest thick object: the eight border
    // pixels are marked 2 (a); the centre is the associated point of the four
    // edge midpoints, the corners' potential sectors are empty (b); peeling
    // removes all eight (c); the centre alone is thin, so the loop ends.
    const Mask m = thin_test::from_rows({".....", ".###.", ".###.", ".###.", "....."});
    Mask out = m;
    const ThinStats stats = xia_thin(out.view(), g_workspace);
    CHECK(out == thin_test::from_rows({".....", ".....", "..#..", ".....", "....."}));
    LONGS_EQUAL(1, stats.passes);
    LONGS_EQUAL(8, stats.peeled_pixels);
    CHECK(stats.converged);
}

TEST(XiaThinning, ThinsAThreePixelBarToItsCentreRowShortenedByOneAtEachEnd) {
    // One pass: rows 1 and 3 are traced once and associated by no one (their
    // potential sectors point at row 2), so they are peeled; the end pixels of
    // row 2 are traced once too (their sector points inward) and go as well.
    const Mask m = thin_test::from_rows({"..........", ".########.", ".########.", ".########.", ".........."});
    const Mask expected =
        thin_test::from_rows({"..........", "..........", "..######..", "..........", ".........."});
    CHECK(thinned(m) == expected);
}

TEST(XiaThinning, KeepsBothRowsOfATwoPixelArmDuringAPassBecauseEachIsTheOthersAssociatedPoint) {
    // A 6x6 block with a two-pixel-wide arm: in the first pass the block
    // loses its border, while each row of the arm lies in the potential
    // sector of the other row's border pixels, is marked twice and stays.
    Mask m(24, 10);
    thin_test::fill_rect(m, 2, 1, 6, 6);
    thin_test::fill_rect(m, 4, 7, 2, 14);
    const Mask out = thinned(m, one_raw_pass());
    for (int col = 7; col < 20; ++col) {
        CHECK(out.black(4, col));
        CHECK(out.black(5, col));
    }
    CHECK(!out.black(2, 1));
    CHECK(!out.black(7, 6));
}

TEST(XiaThinning, KeepsTheEndOfATwoPixelArmAsAnExtremity) {
    // Fig. 3.8's two-pixel end (our reconstruction (c)): without it, the arm
    // would lose its two end pixels every pass and shrink away from its end.
    Mask m(24, 10);
    thin_test::fill_rect(m, 2, 1, 6, 6);
    thin_test::fill_rect(m, 4, 7, 2, 14);
    const Mask out = thinned(m, one_raw_pass());
    CHECK(out.black(4, 20) || out.black(5, 20));
}

TEST(XiaThinning, AssociatesThePixelBesideAFortyFiveDegreeTipWithThePixelBeforeIt) {
    // The exception of Fig. 3.8-c.4 as reconstructed: the contour runs
    // P_i = (2,2) -> P_{i+1} = (1,3), the tip of a 45-degree spike ->
    // P_{i+2} = (1,2). (1,2) is the 4-neighbour P_i and P_{i+1} share; a
    // three-pixel table would drop it from AP(P_i), but it is not in
    // PS(P_{i+1}) (it is P_{i+2}), so eq. 3.9 keeps it: (1,2) is marked
    // twice and survives the pass, the tip (1,3) stays as an extremity.
    const Mask m = thin_test::from_rows({".......", ".###.#.", ".##..#.", ".###.#.", ".##.##.", "......."});
    const Mask expected =
        thin_test::from_rows({".......", "..##.#.", ".##..#.", "..##.#.", "....##.", "......."});
    CHECK(thinned(m, one_raw_pass()) == expected);
}

TEST(XiaThinning, RunsNoPassOnAnObjectThatIsAlreadyThin) {
    // Step 5: the loop runs "until all of the objects become thin"; a two-
    // pixel-wide bar has no interior pixel, so it is thin already.
    Mask m(30, 6);
    thin_test::fill_rect(m, 2, 3, 2, 24);
    Mask out = m;
    const ThinStats stats = xia_thin(out.view(), g_workspace);
    LONGS_EQUAL(0, stats.passes);
    LONGS_EQUAL(0, stats.peeled_pixels);
    CHECK(stats.converged);
}

TEST(XiaThinning, ThinsATwoPixelThickBarToOneUnbrokenLineSpanningItsLength) {
    Mask m(30, 6);
    thin_test::fill_rect(m, 2, 3, 2, 24);
    const Mask out = thinned(m);
    LONGS_EQUAL(1, thin_test::objects(out));
    LONGS_EQUAL(0, thin_test::count_2x2_blocks(out));
    for (int col = 4; col < 26; ++col) {
        CHECK(out.black(2, col) || out.black(3, col));
    }
}

TEST(XiaThinning, KeepsATwoByTwoBlockAsOneConnectedPiece) {
    const Mask m = thin_test::from_rows({"....", ".##.", ".##.", "...."});
    const Mask out = thinned(m);
    LONGS_EQUAL(1, thin_test::objects(out));
    LONGS_EQUAL(0, thin_test::count_2x2_blocks(out));
}

TEST(XiaThinning, KeepsAOnePixelHoleInAThickSquare) {
    // The hole contour is traced on its own (object on the left, clockwise
    // around the hole), so the ring around the hole is not peeled away.
    Mask m(11, 11);
    thin_test::fill_rect(m, 1, 1, 9, 9);
    m.at(5, 5) = 0;
    const Mask out = thinned(m);
    LONGS_EQUAL(1, thin_test::holes(out));
    LONGS_EQUAL(1, thin_test::objects(out));
}

TEST(XiaThinning, KeepsTwoDiagonallyTouchingHolesApart) {
    // Background is 4-connected: the two white pixels are two holes, and the
    // black pixels between them are on both hole contours.
    Mask m(12, 12);
    thin_test::fill_rect(m, 1, 1, 10, 10);
    m.at(5, 5) = 0;
    m.at(6, 6) = 0;
    const Mask out = thinned(m);
    LONGS_EQUAL(2, thin_test::holes(out));
    LONGS_EQUAL(1, thin_test::objects(out));
}

TEST(XiaThinning, ThinsAFullyBlackImageToOneThinPiece) {
    Mask m(40, 30);
    thin_test::fill_rect(m, 0, 0, 30, 40);
    const Mask out = thinned(m);
    LONGS_EQUAL(1, thin_test::objects(out));
    LONGS_EQUAL(0, thin_test::count_reducible_2x2_blocks(out));
    CHECK(out.count() > 10);
}

TEST(XiaThinning, ThinsAFullyBlackFrameWithTheFrameWorkspace) {
    Mask m(160, 120);
    thin_test::fill_rect(m, 0, 0, 120, 160);
    Mask out = m;
    const ThinStats stats = xia_thin(out.view(), g_frame_workspace);
    CHECK(stats.converged);
    LONGS_EQUAL(1, thin_test::objects(out));
    LONGS_EQUAL(0, thin_test::count_reducible_2x2_blocks(out));
}

TEST(XiaThinning, ThinsACheckerboardWithoutOverflowingThePools) {
    // The worst case of the BorderPoint pool: every black pixel lies on four
    // one-pixel hole contours. A checkerboard is already thin.
    Mask m(160, 120);
    for (int r = 0; r < 120; ++r) {
        for (int c = 0; c < 160; ++c) {
            m.at(r, c) = static_cast<uint8_t>((r + c) % 2);
        }
    }
    Mask out = m;
    (void)xia_thin(out.view(), g_frame_workspace);
    CHECK(out == m);
}

TEST(XiaThinning, HonoursTheViewStride) {
    // A 6x5 view inside a 9-wide buffer: the pixels beyond the view's width
    // are neither read as object nor written.
    std::vector<uint8_t> buffer(9 * 5, 0);
    for (int r = 1; r < 4; ++r) {
        for (int c = 0; c < 9; ++c) {
            buffer[static_cast<size_t>(r * 9 + c)] = c < 6 ? 1 : 7;
        }
    }
    app::vision::GrayView view{buffer.data(), 6, 5, 9};
    (void)xia_thin(view, g_workspace);
    LONGS_EQUAL(7, buffer[static_cast<size_t>(2 * 9 + 6)]);
    LONGS_EQUAL(1, buffer[static_cast<size_t>(2 * 9 + 2)]);
    LONGS_EQUAL(0, buffer[static_cast<size_t>(1 * 9 + 2)]);
}

TEST(XiaThinning, StopsWithinThePassBound) {
    Mask m(64, 64);
    thin_test::fill_disc(m, 32, 32, 30);
    Mask out = m;
    const ThinStats stats = xia_thin(out.view(), g_workspace);
    CHECK(stats.passes <= 64 / 2 + 1);
    CHECK(stats.converged);
}

TEST(XiaThinning, ReportsThePixelsItRemoved) {
    Mask m(30, 20);
    thin_test::fill_rect(m, 3, 3, 8, 20);
    Mask out = m;
    const ThinStats stats = xia_thin(out.view(), g_workspace);
    LONGS_EQUAL(m.count() - out.count(), stats.pixels_removed);
    LONGS_EQUAL(stats.peeled_pixels + stats.narrowed_pixels, stats.pixels_removed);
}

TEST(XiaThinning, StopsAfterTheRequestedNumberOfPasses) {
    Mask m(40, 40);
    thin_test::fill_rect(m, 5, 5, 30, 30);
    Mask out = m;
    const ThinStats stats = xia_thin(out.view(), g_workspace, one_raw_pass());
    LONGS_EQUAL(1, stats.passes);
    CHECK(!stats.converged);
    LONGS_EQUAL(28 * 28, out.count());  // exactly the border ring is gone
}

// ---- the property suite ------------------------------------------------------------------------

TEST_GROUP(XiaThinningProperties) {};

TEST(XiaThinningProperties, ThinsBarsOfThicknessOneToTenAtSixAnglesToSkeletons) {
    const double angles[] = {0.0, 15.0, 30.0, 45.0, 60.0, 90.0};
    for (int thickness = 1; thickness <= 10; ++thickness) {
        for (double angle : angles) {
            const std::string name = "bar t=" + std::to_string(thickness) + " a=" + std::to_string(angle);
            check_skeleton_properties(name.c_str(), bar(thickness, angle));
        }
    }
}

TEST(XiaThinningProperties, KeepsTheSkeletonOfABarWithinOneHalfWidthOfItsEnds) {
    // The skeleton of a straight bar spans it: it ends no farther in from
    // each end than half the thickness plus a pixel.
    for (int thickness = 1; thickness <= 10; ++thickness) {
        Mask m(60, 20);
        thin_test::fill_rect(m, 5, 5, thickness, 50);
        const Mask out = thinned(m);
        const int slack = thickness / 2 + 1;
        bool left = false;
        bool right = false;
        for (int r = 0; r < 20; ++r) {
            for (int c = 5; c <= 5 + slack; ++c) {
                left = left || out.black(r, c);
            }
            for (int c = 54 - slack; c <= 54; ++c) {
                right = right || out.black(r, c);
            }
        }
        CHECK_TEXT(left && right, ("bar thickness " + std::to_string(thickness)).c_str());
    }
}

TEST(XiaThinningProperties, KeepsBothEndsOfThinCurves) {
    // One-pixel curves: a diagonal, a staircase, an arc and a "V".
    std::vector<Mask> curves;
    Mask diagonal(20, 20);
    for (int i = 2; i < 17; ++i) {
        diagonal.at(i, i) = 1;
    }
    curves.push_back(diagonal);
    curves.push_back(thin_test::from_rows({"##.....", ".##....", "..###..", "....##.", "......#"}));
    Mask arc(30, 30);
    for (int deg = 0; deg <= 180; ++deg) {
        arc.set(static_cast<int>(std::lround(15 + 12 * std::sin(deg * M_PI / 180.0))),
                static_cast<int>(std::lround(15 + 12 * std::cos(deg * M_PI / 180.0))));
    }
    curves.push_back(arc);
    curves.push_back(thin_test::from_rows({"#.....#", ".#...#.", "..#.#..", "...#..."}));
    for (const Mask& curve : curves) {
        const Mask out = thinned(curve);
        for (int end : thin_test::end_pixels(curve)) {
            CHECK(out.pixels[static_cast<size_t>(end)] != 0);
        }
    }
}

TEST(XiaThinningProperties, ThinsARingToOneClosedCurve) {
    Mask m(60, 60);
    thin_test::fill_disc(m, 30, 30, 25);
    thin_test::fill_disc(m, 30, 30, 15, 0);
    check_skeleton_properties("ring", m);
}

TEST(XiaThinningProperties, ThinsATwoHoleShape) {
    Mask m(60, 40);
    thin_test::fill_rect(m, 4, 4, 32, 52);
    thin_test::clear_rect(m, 12, 12, 16, 12);
    thin_test::clear_rect(m, 12, 34, 16, 12);
    check_skeleton_properties("two holes", m);
}

TEST(XiaThinningProperties, ThinsACrossAnLAndATToSkeletons) {
    Mask cross(50, 50);
    thin_test::fill_rect(cross, 20, 3, 9, 44);
    thin_test::fill_rect(cross, 3, 20, 44, 9);
    check_skeleton_properties("cross", cross);
    Mask ell(50, 50);
    thin_test::fill_rect(ell, 5, 5, 40, 8);
    thin_test::fill_rect(ell, 37, 5, 8, 40);
    check_skeleton_properties("L", ell);
    Mask tee(50, 50);
    thin_test::fill_rect(tee, 5, 5, 7, 40);
    thin_test::fill_rect(tee, 5, 22, 40, 7);
    check_skeleton_properties("T", tee);
}

TEST(XiaThinningProperties, ThinsAThickCrossToOneJunctionNearItsCentre) {
    Mask m(50, 50);
    thin_test::fill_rect(m, 20, 3, 9, 44);
    thin_test::fill_rect(m, 3, 20, 44, 9);
    const Mask out = thinned(m);
    int junctions_near_centre = 0;
    int junctions_elsewhere = 0;
    for (int r = 0; r < 50; ++r) {
        for (int c = 0; c < 50; ++c) {
            if (out.black(r, c) && thin_test::neighbour_count(out, r, c) >= 3) {
                const bool near = std::abs(r - 24) <= 3 && std::abs(c - 24) <= 3;
                junctions_near_centre += near ? 1 : 0;
                junctions_elsewhere += near ? 0 : 1;
            }
        }
    }
    CHECK(junctions_near_centre >= 1);
    LONGS_EQUAL(0, junctions_elsewhere);
}

TEST(XiaThinningProperties, ThinsFilledRectanglesAndDiscsToSkeletons) {
    Mask rect(50, 40);
    thin_test::fill_rect(rect, 5, 5, 20, 35);
    check_skeleton_properties("rectangle", rect);
    for (int radius = 1; radius <= 18; ++radius) {
        Mask disc(40, 40);
        thin_test::fill_disc(disc, 19.5, 20, radius);
        check_skeleton_properties(("disc r=" + std::to_string(radius)).c_str(), disc);
    }
}

TEST(XiaThinningProperties, ThinsShapesTouchingTheImageBorder) {
    Mask band(40, 30);
    thin_test::draw_band(band, 20, 15, 30, 7);  // leaves the image on two sides
    check_skeleton_properties("band", band);
    Mask corner(30, 30);
    thin_test::fill_rect(corner, 0, 0, 12, 12);
    check_skeleton_properties("corner block", corner);
    Mask edge(30, 30);
    thin_test::fill_rect(edge, 0, 5, 30, 6);  // top to bottom
    check_skeleton_properties("full-height bar", edge);
    const Mask out = thinned(edge);
    bool top = false;
    bool bottom = false;
    for (int c = 0; c < 30; ++c) {
        top = top || out.black(0, c) || out.black(1, c) || out.black(2, c) || out.black(3, c);
        bottom = bottom || out.black(29, c) || out.black(28, c) || out.black(27, c) || out.black(26, c);
    }
    CHECK(top && bottom);
}

TEST(XiaThinningProperties, ThinsTwoCrossingTapeBandsToSkeletons) {
    for (int width = 6; width <= 10; ++width) {
        Mask m(160, 120);
        thin_test::draw_band(m, 80, 60, 20, width);
        thin_test::draw_band(m, 80, 60, 110, width);
        check_skeleton_properties(("tape bands w=" + std::to_string(width)).c_str(), m);
    }
}

TEST(XiaThinningProperties, ThinsTwoHundredRandomBlobsToSkeletons) {
    for (unsigned seed = 0; seed < 200; ++seed) {
        check_skeleton_properties(("blob seed " + std::to_string(seed)).c_str(), thin_test::random_blobs(seed, 60, 50));
    }
}

TEST(XiaThinningProperties, GivesTheSameSkeletonWithBothWorkspaces) {
    for (unsigned seed = 0; seed < 20; ++seed) {
        const Mask m = thin_test::random_blobs(seed, 160, 120);
        Mask with_frame = m;
        (void)xia_thin(with_frame.view(), g_frame_workspace);
        CHECK(with_frame == thinned(m));
    }
}

TEST(XiaThinningProperties, StaysWithinTwoPixelsOfItsMirrorImage) {
    // Contour following is order dependent: mirroring the input changes the
    // skeleton, but only by a pixel or two (vision-v4l2.md section 1.2).
    for (unsigned seed = 0; seed < 30; ++seed) {
        const Mask m = thin_test::random_blobs(seed, 60, 50);
        Mask mirrored(60, 50);
        for (int r = 0; r < 50; ++r) {
            for (int c = 0; c < 60; ++c) {
                mirrored.at(r, 59 - c) = m.at(r, c);
            }
        }
        const Mask a = thinned(m);
        const Mask b_mirrored = thinned(mirrored);
        Mask b(60, 50);
        for (int r = 0; r < 50; ++r) {
            for (int c = 0; c < 60; ++c) {
                b.at(r, 59 - c) = b_mirrored.at(r, c);
            }
        }
        CHECK_TEXT(thin_test::hausdorff_px(a, b) <= 2.5, ("seed " + std::to_string(seed)).c_str());
    }
}
