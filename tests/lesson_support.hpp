// What the lesson suites share: a lesson file's text around a list of steps, and that text read.
#pragma once

#include "lesson.hpp"

#include <QtGlobal>

#include <string>

namespace hstest {

inline const std::string kLessonHeader = R"("format": "hydroservo-lesson", "version": 1, "title": "T", )";

// {"format": ..., "version": 1, "title": "T", "steps": [STEPS]}
inline std::string lessonText(const std::string& steps)
{
    return "{" + kLessonHeader + R"("steps": [)" + steps + "]}";
}

// The lesson of lessonText(steps); a refusal stops the test program.
inline hs::Lesson parsedLesson(const std::string& steps)
{
    const hs::LessonResult r = hs::parseLesson(lessonText(steps), "t.json");
    if (!r.error.empty())
        qFatal("lesson refused: %s", r.error.c_str());
    return r.lesson;
}

} // namespace hstest
