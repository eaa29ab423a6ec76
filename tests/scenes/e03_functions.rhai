// E3: f cycles the math functions; each one has its golden.
set("function", 0);
screenshot("function-0");
for i in 1..7 {
    press("f");
    screenshot(`function-${i}`);
}
at(0, || assert(get("function") == 6, "six f presses reach the sixth function"));
wait(0.1);
press("f");
at(0, || assert(get("function") == 0, "f after the last function wraps to flat"));
