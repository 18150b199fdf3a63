// The lesson panel (the "Lesson" dock tab): one step of the LessonSession at a time. From the top:
// the lesson's title, "Step i of n" and the step's title, its text, the prediction (a question and
// its choices in the lesson's fixed shuffled order, answered before the run), the Run button, then
// after the run what the lesson says of each choice, the answer beside the student's choice, the
// explanation, each check with its measured value and whether it held, and where the cursor was
// put; then the student's own explanation of the step (kept in the report), and at the top the
// student's name and the date for the report; at the bottom Back, Next, Restart and "Let me
// explore". Everything it
// shows comes from the session; the buttons call the session.
#pragma once

#include <QStringList>
#include <QWidget>

#include <utility>
#include <vector>

class QButtonGroup;
class QLineEdit;
class QPlainTextEdit;
class QGroupBox;
class QLabel;
class QPushButton;
class QScrollArea;
class QVBoxLayout;

namespace hsui {

class LessonSession;

class LessonPanel : public QWidget {
    Q_OBJECT
public:
    explicit LessonPanel(LessonSession& session, QWidget* parent = nullptr);

    // What is shown, for the tests.
    QString headingText() const; // "Step 1 of 2: A slow sine with friction"
    QString stepText() const;
    QString statusText() const;
    bool resultsVisible() const; // the answer, explanation and checks (only after the run)
    QString answerText() const;
    QString explanationText() const;
    QStringList checkTexts() const; // one line per check (lessontext.hpp's checkLine)
    QString seekText() const;
    QPushButton* runButton() const { return m_run; }
    QPushButton* startButton() const { return m_start; }
    QPushButton* backButton() const { return m_back; }
    QPushButton* nextButton() const { return m_next; }
    QPushButton* restartButton() const { return m_restart; }
    QPushButton* exploreButton() const { return m_explore; }
    QButtonGroup* choices() const { return m_choices; }
    // The choices' indices in the order shown (hs::choiceOrder) and, after the run, what the lesson
    // says of each ("Right. ..." / "Wrong. ..."), in that order.
    std::vector<int> shownChoices() const;
    QStringList verdictTexts() const;
    // The student's fields: name and date (the lesson's), and this step's explanation.
    QLineEdit* nameField() const { return m_name; }
    QLineEdit* dateField() const { return m_date; }
    QPlainTextEdit* explanationField() const { return m_ownExplanation; }

signals:
    // "Start the first lesson", offered while no lesson is open.
    void startWanted();

private:
    void showStep();
    void showState();

    LessonSession& m_session;
    QScrollArea* m_scroll = nullptr;
    QLabel* m_lessonTitle = nullptr;
    QLabel* m_heading = nullptr;
    QLabel* m_text = nullptr;
    QGroupBox* m_predictBox = nullptr;
    QLabel* m_question = nullptr;
    QVBoxLayout* m_choiceColumn = nullptr;
    QButtonGroup* m_choices = nullptr;
    std::vector<std::pair<int, QLabel*>> m_verdicts; // a choice's index and its label
    QGroupBox* m_studentBox = nullptr;
    QLineEdit* m_name = nullptr;
    QLineEdit* m_date = nullptr;
    QPlainTextEdit* m_ownExplanation = nullptr;
    QLabel* m_ownLabel = nullptr;
    QPushButton* m_run = nullptr;
    QPushButton* m_start = nullptr;
    QLabel* m_status = nullptr;
    QWidget* m_results = nullptr;
    QLabel* m_answer = nullptr;
    QLabel* m_explain = nullptr;
    QLabel* m_checks = nullptr;
    QStringList m_checkLines;
    QLabel* m_seek = nullptr;
    QPushButton* m_back = nullptr;
    QPushButton* m_next = nullptr;
    QPushButton* m_restart = nullptr;
    QPushButton* m_explore = nullptr;
};

} // namespace hsui
