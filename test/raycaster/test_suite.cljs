(ns raycaster.test-suite
  "The unit test suite: every test namespace under test/raycaster (those
  whose name ends in -test). ClojureScript cannot discover namespaces at run
  time, so they are listed here, twice: in the `:require` (so they are
  compiled) and in `namespaces` (so the runners can check what ran).
  `npm test` (script/test.js) fails when a test/raycaster/*_test.cljs file
  is missing from either list."
  (:require [raycaster.camera-test]
            [raycaster.cast-property-test]
            [raycaster.cast-test]
            [raycaster.cast.registry-test]
            [raycaster.cast.dda-f32-test]
            [raycaster.cast.dda-fixed-test]
            [raycaster.cast.faces-test]
            [raycaster.cast.leaf-test]
            [raycaster.cell-test]
            [raycaster.exact-test]
            [raycaster.fuzz-test]
            [raycaster.explain-test]
            [raycaster.families-test]
            [raycaster.door-test]
            [raycaster.grid-test]
            [raycaster.hud-test]
            [raycaster.input-test]
            [raycaster.lab.measure-test]
            [raycaster.lab.run-test]
            [raycaster.lab.warmup-test]
            [raycaster.render.meter-test]
            [raycaster.parallel-test]
            [raycaster.player-test]
            [raycaster.render.frame-test]
            [raycaster.render.minimap-test]
            [raycaster.render.overlay-test]
            [raycaster.render.plan-test]
            [raycaster.render.palette-test]
            [raycaster.render.pixels-test]
            [raycaster.render.sprites-test]
            [raycaster.render.topdown-test]
            [raycaster.render.view-test]
            [raycaster.scale-test]
            [raycaster.settings-test]
            [raycaster.share-test]
            [raycaster.stability-report-test]
            [raycaster.stability-test]
            [raycaster.state-test]
            [raycaster.state.editor-test]
            [raycaster.state.explain-test]
            [raycaster.render.texture-test]
            [raycaster.things-test]
            [raycaster.ui-test]
            [raycaster.url-test]
            [raycaster.worker-test]
            [raycaster.world-test]))

(def namespaces
  "The test namespaces, as symbols."
  '[raycaster.camera-test
    raycaster.cast-property-test
    raycaster.cast-test
    raycaster.cast.registry-test
    raycaster.cast.dda-f32-test
    raycaster.cast.dda-fixed-test
    raycaster.cast.faces-test
    raycaster.cast.leaf-test
    raycaster.cell-test
    raycaster.exact-test
    raycaster.fuzz-test
    raycaster.explain-test
    raycaster.families-test
    raycaster.door-test
    raycaster.grid-test
    raycaster.hud-test
    raycaster.input-test
    raycaster.lab.measure-test
    raycaster.lab.run-test
    raycaster.lab.warmup-test
    raycaster.render.meter-test
    raycaster.parallel-test
    raycaster.player-test
    raycaster.render.frame-test
    raycaster.render.minimap-test
    raycaster.render.overlay-test
    raycaster.render.plan-test
    raycaster.render.palette-test
    raycaster.render.pixels-test
    raycaster.render.sprites-test
    raycaster.render.topdown-test
    raycaster.render.view-test
    raycaster.scale-test
    raycaster.settings-test
    raycaster.share-test
    raycaster.stability-report-test
    raycaster.stability-test
    raycaster.state-test
    raycaster.state.editor-test
    raycaster.state.explain-test
    raycaster.render.texture-test
    raycaster.things-test
    raycaster.ui-test
    raycaster.url-test
    raycaster.worker-test
    raycaster.world-test])
