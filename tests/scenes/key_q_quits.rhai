// q quits (Escape too): the timeline stops there, nothing after it runs.
screenshot("before-q");
wait(0.5);
press("q");
wait(0.5);
at(0, || assert(false, "an event after q ran"));
screenshot("after-q-never-taken");
