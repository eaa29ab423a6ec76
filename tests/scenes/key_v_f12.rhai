// v (reload) and F12 (screenshot) ask the program, not the scene. The files are unchanged
// here, so after v rebuilds every program the frame is the golden one.
// tests/it/keys_v_f12.rs changes a shader on disk to show that v re-reads it (and another key
// does not) and that F12 writes the frame it is pressed on.
set("function", 4);
press("v");
press("F12");
at(0, || assert(get("function") == 4, "the scene state stays"));
wait(0.1);
screenshot("function-4");
