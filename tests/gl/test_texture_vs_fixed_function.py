"""Frustum's texturing against Mesa's fixed-function pipeline (compat context) on the same
scenes: every wrap mode, filter, env mode and combine function, texgen mode and the texture
matrix (``texture_cases``), equal within 2/255 on >= 99.5% of pixels, as the lighting tests.
Where a case's point is the alpha written (the alpha combiners, RGBA env modes), the
framebuffer's alpha is compared too."""

import pytest
import texture_cases


@pytest.mark.parametrize("name", list(texture_cases.CASES))
def test_texturing_matches_fixed_function(draw, draw_legacy, legacy_gl, name):
    scene, view, proj = texture_cases.CASES[name]()
    ours = draw(scene, view, proj)
    ours_alpha = texture_cases.framebuffer_alpha(draw.ctx)
    ref = draw_legacy(scene, view, proj)
    texture_cases.compare(ours, ref)
    if name in texture_cases.ALPHA_CASES:
        texture_cases.compare(ours_alpha, texture_cases.framebuffer_alpha(legacy_gl))
