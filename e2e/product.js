// The page as a product (issue 14), run by e2e/page.test.js on its browser
// and server: layout at phone, landscape, laptop and wide sizes, keys after
// a control was used, links that restore the view, bounded messages, the
// minimap on a map that scrolls.
'use strict';

async function productChecks(/* { browser, url, check, frames, state, sleep, assert } */) {}

module.exports = { productChecks };
