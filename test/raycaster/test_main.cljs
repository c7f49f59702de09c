(ns raycaster.test-main
  "The entry point of the unit test bundle (build/test.edn, out/test.js):
  one compiled suite for every engine. Under Node, script/node-tests.js
  loads the bundle and calls `raycaster.test-runner/run`; in a browser
  Karma loads it and `raycaster.karma-runner` answers Karma's start."
  (:require [raycaster.karma-runner]
            [raycaster.test-runner]))
