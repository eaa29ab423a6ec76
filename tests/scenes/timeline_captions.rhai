// caption(text, seconds): burned into the frame for its duration, then gone.
caption("Fct(x, y) = saddle", 1.0);
screenshot("with-caption");
wait(0.5);
caption("and a second line", 1.5);
screenshot("two-captions");
wait(1.0);
screenshot("after-the-first");
wait(1.0);
screenshot("no-caption");
